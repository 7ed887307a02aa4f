// One NLOS range (+0.5 m to +5 m) among >= 5 anchors: the chi-square / leave-one-out test must
// name the bad anchor in >= 95 % of trials, and the RMSE must stay <= 1.3 sqrt(CRLB) of the fix
// without that anchor. Also: no outlier => (almost) no rejection.
// 3-D is tested from 6 anchors: with 5, leaving one out leaves 1 dof, and in this layout the bad
// range is left out in ~78 % of trials (~17 % are refused as "cannot tell which one").
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cstdio>
#include <string>

#include "scenarios.hpp"
#include "uwb/localization/crlb.hpp"
#include "uwb/localization/localizer.hpp"

namespace uwb::localization {
namespace {

struct OutlierCase {
  int dimensions;
  int anchors;
};

std::string case_name(const testing::TestParamInfo<OutlierCase>& info) {
  return std::to_string(info.param.dimensions) + "D_" + std::to_string(info.param.anchors) +
         "anchors";
}

class OneOutlier : public testing::TestWithParam<OutlierCase> {};

std::vector<Eigen::Vector3d> all_tags(int anchors, int dimensions) {
  auto tags = test::tags_inside(anchors, dimensions);
  for (const auto& t : test::tags_outside(anchors, dimensions)) tags.push_back(t);
  return tags;
}

TEST_P(OneOutlier, DetectedAndLeftOut) {
  const OutlierCase c = GetParam();
  constexpr double kSigma = 0.05;
  constexpr int kTrialsPerTag = 500;  // 20 tags (10 inside, 10 outside): 10 000 trials
  Options options;
  options.dimensions = c.dimensions;
  options.tag_height = 1.0;
  const Localizer localizer(options);
  const auto anchors = test::anchor_layout(c.anchors, c.dimensions);
  std::mt19937_64 rng(777u + 10u * c.anchors + c.dimensions);
  std::uniform_real_distribution<double> bias(0.5, 5.0);
  std::uniform_int_distribution<int> pick(0, c.anchors - 1);

  int trials = 0, detected = 0, named = 0, wrong = 0, failed = 0;
  double sum_error2 = 0.0, sum_bound = 0.0;
  for (const Eigen::Vector3d& tag : all_tags(c.anchors, c.dimensions)) {
    auto ranges = test::exact_ranges(anchors, tag, kSigma);
    std::vector<double> truth;
    for (const auto& r : ranges) truth.push_back(r.distance_m);
    std::vector<double> bound_without(c.anchors);
    for (int j = 0; j < c.anchors; ++j) {
      auto reduced = ranges;
      reduced.erase(reduced.begin() + j);
      const Crlb b = crlb(tag, reduced, options);
      ASSERT_TRUE(b.ok);
      bound_without[j] = b.trace;
    }
    for (int k = 0; k < kTrialsPerTag; ++k) {
      test::add_noise(ranges, truth, kSigma, rng);
      const int bad = pick(rng);
      ranges[bad].distance_m += bias(rng);
      const Fix fix = localizer.solve(ranges);
      ++trials;
      if (!fix.ok) {
        ++failed;
        continue;
      }
      bool left_out = false;
      for (int r = 0; r < fix.rejected_count; ++r) {
        left_out = left_out || fix.rejected_indices[r] == static_cast<std::size_t>(bad);
      }
      EXPECT_EQ(fix.anchors_used, c.anchors - fix.rejected_count);
      if (left_out) {
        ++detected;
        if (fix.rejected_count == 1) {
          ++named;
          EXPECT_EQ(*fix.rejected_index, static_cast<std::size_t>(bad));
          EXPECT_EQ(*fix.rejected_anchor_id, ranges[bad].anchor_id);
        }
      } else if (fix.rejected_count > 0) {
        ++wrong;
      }
      sum_error2 += (fix.position - tag).squaredNorm();
      sum_bound += bound_without[bad];
    }
  }
  const double rate = static_cast<double>(detected) / trials;
  const double ratio = std::sqrt(sum_error2 / sum_bound);
  std::printf(
      "[outlier] %dD %2d anchors: left out %.2f %% (named alone %.2f %%, wrong anchor %d, "
      "no fix %d of %d), RMSE/sqrt(CRLB without it) = %.4f\n",
      c.dimensions, c.anchors, 100.0 * rate, 100.0 * named / trials, wrong, failed, trials, ratio);
  EXPECT_GE(rate, 0.95);
  EXPECT_LE(ratio, 1.3);
}

INSTANTIATE_TEST_SUITE_P(MonteCarlo, OneOutlier,
                         testing::Values(OutlierCase{2, 5}, OutlierCase{2, 6}, OutlierCase{2, 8},
                                         OutlierCase{2, 16}, OutlierCase{3, 6}, OutlierCase{3, 8},
                                         OutlierCase{3, 16}),
                         case_name);

TEST(OutlierRejection, CleanRangesAreRarelyRejected) {
  constexpr double kSigma = 0.05;
  Options options;
  options.dimensions = 2;
  options.tag_height = 1.0;
  const Localizer localizer(options);
  const auto anchors = test::anchor_layout(8, 2);
  std::mt19937_64 rng(99);
  int rejected = 0, trials = 0;
  for (const auto& tag : all_tags(8, 2)) {
    auto ranges = test::exact_ranges(anchors, tag, kSigma);
    std::vector<double> truth;
    for (const auto& r : ranges) truth.push_back(r.distance_m);
    for (int k = 0; k < 500; ++k, ++trials) {
      test::add_noise(ranges, truth, kSigma, rng);
      const Fix fix = localizer.solve(ranges);
      ASSERT_TRUE(fix.ok);
      rejected += fix.rejected_index ? 1 : 0;
    }
  }
  // False-alarm probability 1e-3 by default: expect ~10 of 10 000.
  EXPECT_LE(rejected, 30) << rejected << " of " << trials;
}

TEST(OutlierRejection, DisabledKeepsEveryRangeAndScalesTheCovariance) {
  Options options;
  options.dimensions = 2;
  options.tag_height = 1.0;
  options.reject_outliers = false;
  const Localizer localizer(options);
  const Eigen::Vector3d tag(4.0, 3.0, 1.0);
  auto ranges = test::exact_ranges(test::anchor_layout(8, 2), tag, 0.05);
  ranges[2].distance_m += 2.0;
  const Fix fix = localizer.solve(ranges);
  ASSERT_TRUE(fix.ok);
  EXPECT_FALSE(fix.rejected_index.has_value());
  EXPECT_EQ(fix.anchors_used, 8);
  EXPECT_FALSE(fix.consistent);
  // Honest: the scaled covariance covers the error the bad range causes.
  const Eigen::Vector2d error = (fix.position - tag).head<2>();
  const Eigen::Matrix2d covariance = fix.covariance.topLeftCorner<2, 2>();
  const double nees = error.dot(covariance.inverse() * error);
  EXPECT_LT(nees, 13.8);  // chi-square(2) at 1e-3
}

TEST(OutlierRejection, FourAnchorsIn2DAreNotEnoughToName) {
  Options options;
  options.dimensions = 2;
  options.tag_height = 1.0;
  const Localizer localizer(options);
  auto ranges = test::exact_ranges(test::anchor_layout(4, 2), {4.0, 3.0, 1.0}, 0.05);
  ranges[1].distance_m += 2.0;
  const Fix fix = localizer.solve(ranges);
  ASSERT_TRUE(fix.ok);
  EXPECT_FALSE(fix.rejected_index.has_value());  // outlier_min_anchors = 5
  EXPECT_FALSE(fix.consistent);
}

}  // namespace
}  // namespace uwb::localization
