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
}

TEST(Dwm1001Calibration, SixAnchors) {
  const MonteCarlo mc = dwm1001_monte_carlo(6, 1000, 20, 6);
  print("6 anchors, 1000 runs", mc);
  EXPECT_GE(mc.estimated.answered_share(), 0.99);  // measured 99.9 %
  EXPECT_GE(mc.oracle.answered_share(), 0.99);     // 100 %
  // Measured: estimated 0.132 m, oracle 0.080 m (ratio 1.64); common bias only 0.129 m, none
  // 0.108 m: with the bridge's correction the common remainder (+0.02 m a pair) is smaller than
  // what estimating it costs.
  EXPECT_LT(mc.estimated.mean_error_m, 0.14);
  EXPECT_LT(mc.oracle.mean_error_m, 0.086);
  EXPECT_LT(mc.estimated.mean_error_m / mc.oracle.mean_error_m, 1.75);
  EXPECT_GT(mc.estimated.mean_error_m / mc.oracle.mean_error_m, 1.2);  // the offsets do cost
}

TEST(Dwm1001Calibration, EightAnchors) {
  const MonteCarlo mc = dwm1001_monte_carlo(8, 1000, 20, 8);
  print("8 anchors, 1000 runs", mc);
  EXPECT_GE(mc.estimated.answered_share(), 0.99);  // measured 100 %
  EXPECT_GE(mc.oracle.answered_share(), 0.99);     // 100 %
  // Measured: estimated 0.099 m, oracle 0.059 m (ratio 1.68); common bias only 0.090 m, none 0.083 m.
  EXPECT_LT(mc.estimated.mean_error_m, 0.105);
  EXPECT_LT(mc.oracle.mean_error_m, 0.063);
  EXPECT_LT(mc.estimated.mean_error_m / mc.oracle.mean_error_m, 1.8);
  EXPECT_GT(mc.estimated.mean_error_m / mc.oracle.mean_error_m, 1.2);
}

}  // namespace
}  // namespace uwb::study::testing
