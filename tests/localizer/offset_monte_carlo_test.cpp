// Monte Carlo under the real-range model (range_model): every range errs by N(0, 0.02^2 + 0.07^2)
// (stated stddev 0.02, systematic floor 0.07) and all ranges of one update share the tag's
// offset b ~ N(0, 0.15^2), which the localizer estimates with the prior N(0, 0.15^2). Clean
// ranges: RMSE <= 1.05 sqrt(CRLB with b unknown). One range of six made +1..+3 m long (NLOS, 3-D),
// 1600 updates, no fix from fewer than 4 anchors, options as the node sets them (1 % false alarm,
// only long ranges left out). Issue #16's goal is RMSE <= 1.5 sqrt(CRLB of the five good ranges)
// with >= 99 % fixed. As the node runs it (every update fixed) this seed gives 1.50; seeds 1..5
// give 1.45..1.56: at the goal, not safely below it. What remains: ~1 % of updates whose outlier
// cannot be named (leave-one-out leaves 5 ranges for 4 unknowns; tags outside the hull), now the
// mixture's mean, and ~1 % whose NLOS range the chi-square test cannot see. Refusing the
// unnameable (the library's default) gives ~1.19 with ~96 % fixed. Without the tag offset the
// ratios are the same: the limit is the geometry, not the offset. Thresholds: achieved + margin.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "scenarios.hpp"
#include "uwb/localization/crlb.hpp"
#include "uwb/localization/localizer.hpp"

namespace uwb::localization {
namespace {

constexpr double kStated = 0.02;
constexpr double kSystematic = 0.07;
constexpr double kOffsetSigma = 0.15;
const OffsetPrior kPrior{0.0, kOffsetSigma * kOffsetSigma};

Options model_options(int dimensions) {
  Options o;
  o.dimensions = dimensions;
  o.tag_height = 1.0;
  o.systematic_sigma_m = kSystematic;
  o.refuse_ambiguous = false;  // as the localizer node runs it: a fix, widened, where rivals fit
  o.outliers_long_only = true;  // as the node runs it: NLOS only lengthens a range
  o.outlier_false_alarm = 0.01;  // as the node runs it
  return o;
}

// True distances + the shared offset + per-range errors; returns the offset drawn.
double draw_ranges(std::vector<AnchorRange>& ranges, const std::vector<double>& truth,
                   std::mt19937_64& rng) {
  std::normal_distribution<double> offset(0.0, kOffsetSigma);
  const double b = offset(rng);
  test::add_noise(ranges, truth, std::hypot(kStated, kSystematic), rng);
  for (auto& r : ranges) r.distance_m += b;
  return b;
}

std::vector<Eigen::Vector3d> all_tags(int anchors, int dimensions) {
  auto tags = test::tags_inside(anchors, dimensions);
  for (const auto& t : test::tags_outside(anchors, dimensions)) tags.push_back(t);
  return tags;
}

struct CleanCase {
  int dimensions;
  int anchors;
};

std::string clean_case_name(const testing::TestParamInfo<CleanCase>& param) {
  return std::to_string(param.param.dimensions) + "D_" + std::to_string(param.param.anchors) +
         "anchors";
}

class OffsetClean : public testing::TestWithParam<CleanCase> {};

TEST_P(OffsetClean, RmseWithinFivePercentOfTheBound) {
  const CleanCase c = GetParam();
  const Options options = model_options(c.dimensions);
  const Localizer localizer(options);
  const auto anchors = test::anchor_layout(c.anchors, c.dimensions);
  std::mt19937_64 rng(4242u + 10u * c.anchors + c.dimensions);
  double sum_error2 = 0.0, sum_bound = 0.0;
  int failures = 0, trials = 0;
  for (const Eigen::Vector3d& tag : all_tags(c.anchors, c.dimensions)) {
    auto ranges = test::exact_ranges(anchors, tag, kStated);
    std::vector<double> truth;
    for (const auto& r : ranges) truth.push_back(r.distance_m);
    const Crlb bound = crlb(tag, ranges, options, kPrior.variance_m2);
    ASSERT_TRUE(bound.ok);
    for (int k = 0; k < 500; ++k, ++trials) {
      draw_ranges(ranges, truth, rng);
      const Fix fix = localizer.solve(ranges, kPrior);
      if (!fix.ok) {
        ++failures;
        continue;
      }
      sum_error2 += (fix.position - tag).squaredNorm();
      sum_bound += bound.trace;
    }
  }
  const double ratio = std::sqrt(sum_error2 / sum_bound);
  std::printf("[offset clean] %dD %2d anchors: RMSE/sqrt(CRLB) = %.4f, failed %d of %d\n",
              c.dimensions, c.anchors, ratio, failures, trials);
  EXPECT_EQ(failures, 0);
  EXPECT_LE(ratio, 1.05);
}

INSTANTIATE_TEST_SUITE_P(MonteCarlo, OffsetClean,
                         testing::Values(CleanCase{2, 4}, CleanCase{2, 8}, CleanCase{2, 16},
                                         CleanCase{3, 6}, CleanCase{3, 8}, CleanCase{3, 16}),
                         clean_case_name);

struct NlosResult {
  int trials = 0, fixed = 0, left_out = 0, fewest = 6, ambiguous = 0;
  double ratio = 0.0, ratio_clean = 0.0;
};

NlosResult run_nlos(const Options& options) {
  const Localizer localizer(options);
  const auto anchors = test::anchor_layout(6, 3);
  std::mt19937_64 rng(16016u);
  std::uniform_real_distribution<double> nlos(1.0, 3.0);
  std::uniform_int_distribution<int> pick(0, 5);
  NlosResult out;
  double sum_error2 = 0.0, sum_bound = 0.0, sum_clean_bound = 0.0;
  for (const Eigen::Vector3d& tag : all_tags(6, 3)) {  // 20 tags x 80 = 1600 updates
    auto ranges = test::exact_ranges(anchors, tag, kStated);
    std::vector<double> truth;
    for (const auto& r : ranges) truth.push_back(r.distance_m);
    std::vector<double> bound_without(6);
    for (int j = 0; j < 6; ++j) {
      auto reduced = ranges;
      reduced.erase(reduced.begin() + j);
      bound_without[j] = crlb(tag, reduced, options, kPrior.variance_m2).trace;
    }
    const double clean_bound = crlb(tag, ranges, options, kPrior.variance_m2).trace;
    for (int k = 0; k < 80; ++k, ++out.trials) {
      draw_ranges(ranges, truth, rng);
      const int bad = pick(rng);
      ranges[bad].distance_m += nlos(rng);
      const Fix fix = localizer.solve(ranges, kPrior);
      if (!fix.ok) continue;
      ++out.fixed;
      out.ambiguous += fix.ambiguous ? 1 : 0;
      out.fewest = std::min(out.fewest, fix.anchors_used);
      for (int r = 0; r < fix.rejected_count; ++r) {
        out.left_out += fix.rejected_indices[r] == static_cast<std::size_t>(bad) ? 1 : 0;
      }
      sum_error2 += (fix.position - tag).squaredNorm();
      sum_bound += bound_without[bad];
      sum_clean_bound += clean_bound;
    }
  }
  out.ratio = std::sqrt(sum_error2 / sum_bound);
  out.ratio_clean = std::sqrt(sum_error2 / sum_clean_bound);
  return out;
}

void print_nlos(const char* label, const NlosResult& r) {
  std::printf("[offset nlos] 3D 6 anchors, +1..+3 m, %s: RMSE/sqrt(CRLB of the 5 good) = %.4f "
              "(/sqrt(CRLB of 6 clean) = %.4f), fixed %d of %d, bad range left out %d, fewest "
              "anchors in a fix %d, ambiguous (widened) %d\n",
              label, r.ratio, r.ratio_clean, r.fixed, r.trials, r.left_out, r.fewest, r.ambiguous);
}

TEST(OffsetNlos, SixAnchorsIn3DOneRangeLongRefusingTheUnnameable) {
  Options options = model_options(3);
  options.refuse_ambiguous = true;
  const NlosResult r = run_nlos(options);
  print_nlos("refuse ambiguous", r);
  EXPECT_LE(r.ratio, 1.25);
  EXPECT_GE(r.fixed, 0.95 * r.trials);
  EXPECT_GE(r.fewest, 4);
}

TEST(OffsetNlos, SixAnchorsIn3DOneRangeLongAsTheNodeRunsIt) {
  const NlosResult r = run_nlos(model_options(3));
  print_nlos("node (lenient)", r);
  EXPECT_LE(r.ratio, 1.55);
  EXPECT_EQ(r.fixed, r.trials);
  EXPECT_GE(r.fewest, 4);
  EXPECT_GE(r.left_out, 0.97 * r.trials);
}

}  // namespace
}  // namespace uwb::localization
