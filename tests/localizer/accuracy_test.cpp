// Monte Carlo accuracy against the Cramér-Rao bound: RMSE <= 1.05 sqrt(CRLB) for 4, 8 and 16
// anchors, 2-D and 3-D, tags inside and outside the anchors' hull, sigma = 5 cm, fixed seeds.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "scenarios.hpp"
#include "uwb/localization/crlb.hpp"
#include "uwb/localization/localizer.hpp"

namespace uwb::localization {
namespace {

struct AccuracyCase {
  int dimensions;
  int anchors;
  bool outside;
};

std::string case_name(const testing::TestParamInfo<AccuracyCase>& info) {
  return std::to_string(info.param.dimensions) + "D_" + std::to_string(info.param.anchors) +
         "anchors_" + (info.param.outside ? "outside" : "inside");
}

class Accuracy : public testing::TestWithParam<AccuracyCase> {};

TEST_P(Accuracy, RmseWithinFivePercentOfCramerRaoBound) {
  const AccuracyCase c = GetParam();
  constexpr double kSigma = 0.05;
  constexpr int kFixesPerTag = 1000;
  Options options;
  options.dimensions = c.dimensions;
  options.tag_height = 1.0;
  const Localizer localizer(options);
  const auto anchors = test::anchor_layout(c.anchors, c.dimensions);
  const auto tags = c.outside ? test::tags_outside(c.anchors, c.dimensions)
                              : test::tags_inside(c.anchors, c.dimensions);
  std::mt19937_64 rng(20240000u + 100u * c.anchors + 10u * c.dimensions + (c.outside ? 1u : 0u));

  double sum_error2 = 0.0;
  double sum_bound = 0.0;
  double worst_tag_ratio = 0.0;
  int failures = 0;
  for (const Eigen::Vector3d& tag : tags) {
    auto ranges = test::exact_ranges(anchors, tag, kSigma);
    std::vector<double> truth;
    for (const auto& r : ranges) truth.push_back(r.distance_m);
    const Crlb bound = crlb(tag, ranges, options);
    ASSERT_TRUE(bound.ok);
    double tag_error2 = 0.0;
    for (int k = 0; k < kFixesPerTag; ++k) {
      test::add_noise(ranges, truth, kSigma, rng);
      const Fix fix = localizer.solve(ranges);
      if (!fix.ok) {
        ++failures;
        continue;
      }
      tag_error2 += (fix.position - tag).squaredNorm();
    }
    sum_error2 += tag_error2;
    sum_bound += kFixesPerTag * bound.trace;
    worst_tag_ratio =
        std::max(worst_tag_ratio, std::sqrt(tag_error2 / (kFixesPerTag * bound.trace)));
  }
  const double ratio = std::sqrt(sum_error2 / sum_bound);
  std::printf(
      "[accuracy] %dD %2d anchors %-7s: RMSE/sqrt(CRLB) = %.4f (worst tag %.4f), "
      "sqrt(mean CRLB) = %.4f m, failed fixes %d\n",
      c.dimensions, c.anchors, c.outside ? "outside" : "inside", ratio, worst_tag_ratio,
      std::sqrt(sum_bound / (kFixesPerTag * tags.size())), failures);
  EXPECT_EQ(failures, 0);
  EXPECT_LE(ratio, 1.05);
  EXPECT_GE(ratio, 0.9);  // an estimator far below the bound would mean a wrong bound
}

INSTANTIATE_TEST_SUITE_P(MonteCarlo, Accuracy,
                         testing::Values(AccuracyCase{2, 4, false}, AccuracyCase{2, 4, true},
                                         AccuracyCase{2, 8, false}, AccuracyCase{2, 8, true},
                                         AccuracyCase{2, 16, false}, AccuracyCase{2, 16, true},
                                         AccuracyCase{3, 4, false}, AccuracyCase{3, 4, true},
                                         AccuracyCase{3, 8, false}, AccuracyCase{3, 8, true},
                                         AccuracyCase{3, 16, false}, AccuracyCase{3, 16, true}),
                         case_name);

}  // namespace
}  // namespace uwb::localization
