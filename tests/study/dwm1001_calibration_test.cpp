// The calibrator on the dwm1001 ranging model, 6 and 8 anchors in 2-D (dwm1001_monte_carlo.hpp):
// every round answered, and the mean anchor error against an oracle that knows the devices'
// true offsets. The bounds are what was measured (printed) plus a small margin.
#include "dwm1001_monte_carlo.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace uwb::study::testing {
namespace {

void print(const char* label, const MonteCarlo& mc) {
  std::printf("%s: answered (estimated / oracle / common / none) %.1f / %.1f / %.1f / %.1f %%; mean "
              "anchor error estimated %.4f m, oracle %.4f m, common bias only %.4f m, no offsets %.4f m; "
              "ratio estimated / oracle %.3f\n",
              label, 100.0 * mc.estimated.answered_share(), 100.0 * mc.oracle.answered_share(),
              100.0 * mc.common.answered_share(), 100.0 * mc.no_offsets.answered_share(),
              mc.estimated.mean_error_m, mc.oracle.mean_error_m, mc.common.mean_error_m,
              mc.no_offsets.mean_error_m, mc.estimated.mean_error_m / mc.oracle.mean_error_m);
  const AgainstSimple& c = mc.against_simple;
  std::printf("%s: least squares + common bias %.4f m (answered %.1f %%); the product worse than it in %ld of %ld "
              "rounds (by > 1 cm: %ld), by %.4f m on average, at most %.4f m\n",
              label, mc.simple.mean_error_m, 100.0 * mc.simple.answered_share(), c.worse, c.compared, c.worse_by_1cm,
              c.mean_excess_m, c.max_excess_m);
}

TEST(Dwm1001Calibration, SixAnchors) {
  const MonteCarlo mc = dwm1001_monte_carlo(6, 1000, 20, 6);
  print("6 anchors, 1000 runs", mc);
  EXPECT_GE(mc.estimated.answered_share(), 0.99);  // measured 99.9 %
  EXPECT_GE(mc.oracle.answered_share(), 0.99);     // 100 %
  // Measured: estimated 0.134 m, oracle 0.085 m (ratio 1.58); common bias only 0.134 m, none
  // 0.115 m: with the bridge's correction the common remainder (+0.02 m a pair) is smaller than
  // what estimating it costs.
  EXPECT_LT(mc.estimated.mean_error_m, 0.14);
  EXPECT_LT(mc.oracle.mean_error_m, 0.086);
  EXPECT_LT(mc.estimated.mean_error_m / mc.oracle.mean_error_m, 1.75);
  EXPECT_GT(mc.estimated.mean_error_m / mc.oracle.mean_error_m, 1.2);  // the offsets do cost
  // Against least squares with one common bias, round by round (issue #25's "never worse"):
  // measured 0.134 against 0.163 m on average, but worse in 454 of 998 rounds, in 295 by more than
  // 1 cm, by 0.032 m on average and 1.33 m at most (one round's NLOS pair put on the wrong anchor).
  const AgainstSimple& c = mc.against_simple;
  EXPECT_LT(mc.estimated.mean_error_m, 0.85 * mc.simple.mean_error_m);
  EXPECT_LT(static_cast<double>(c.worse_by_1cm) / static_cast<double>(c.compared), 0.33);
  EXPECT_LT(c.mean_excess_m, 0.04);
}

TEST(Dwm1001Calibration, EightAnchors) {
  const MonteCarlo mc = dwm1001_monte_carlo(8, 1000, 20, 8);
  print("8 anchors, 1000 runs", mc);
  EXPECT_GE(mc.estimated.answered_share(), 0.99);  // measured 100 %
  EXPECT_GE(mc.oracle.answered_share(), 0.99);     // 100 %
  // Measured: estimated 0.098 m, oracle 0.056 m (ratio 1.75); common bias only 0.091 m, none 0.086 m.
  EXPECT_LT(mc.estimated.mean_error_m, 0.105);
  EXPECT_LT(mc.oracle.mean_error_m, 0.063);
  EXPECT_LT(mc.estimated.mean_error_m / mc.oracle.mean_error_m, 1.8);
  EXPECT_GT(mc.estimated.mean_error_m / mc.oracle.mean_error_m, 1.2);
  // Against least squares with one common bias: measured 0.098 against 0.138 m on average, worse
  // in 313 of 1000 rounds, in 205 by more than 1 cm, by 0.021 m on average and 0.19 m at most.
  const AgainstSimple& c = mc.against_simple;
  EXPECT_LT(mc.estimated.mean_error_m, 0.8 * mc.simple.mean_error_m);
  EXPECT_LT(static_cast<double>(c.worse_by_1cm) / static_cast<double>(c.compared), 0.23);
  EXPECT_LT(c.max_excess_m, 0.25);
}

}  // namespace
}  // namespace uwb::study::testing
