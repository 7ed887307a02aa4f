// Monte Carlo of the calibrator on the dwm1001 ranging model (sim/include/uwb/sim/dwm1001.hpp):
// static 2-D networks of N anchors, one round per run (fresh device offsets, pair errors and NLOS
// pairs each run), solved three ways:
//   estimated: the deployment's calibrator (estimate_bias, systematic_sigma_m 0.07,
//              offset_sigma_m 0.06, refuse_ambiguous_outliers false)
//   oracle:    the same calibrator on the ranges minus the true o_i + o_j, without offsets
//   common:    the ranges as measured, one common bias only (estimate_bias, offset_sigma_m 0)
//   no_offsets: the ranges as measured, without offset estimation (what a calibrator that
//              ignores the devices' offsets gets)
//   simple:    plain least squares with one common bias (equal weights, no robust loss): the
//              reference a map must never be worse than (issue #25), compared run by run
// Errors are mean anchor errors after the best 2-D rigid alignment (reflection allowed: the
// mirror image is the gauge's choice) onto the truth.
#pragma once

#include <cstdint>

namespace uwb::study::testing {

struct Way {
  long answered = 0;
  long rounds = 0;
  double mean_error_m = 0.0;  // over the answered rounds
  double answered_share() const { return rounds ? static_cast<double>(answered) / static_cast<double>(rounds) : 0.0; }
};

// The product (estimated) against the simple fit on the same rounds, where both answered.
struct AgainstSimple {
  long compared = 0;
  long worse = 0;            // rounds where the product's error is above the simple fit's
  long worse_by_1cm = 0;     // ... by more than 1 cm
  double mean_excess_m = 0.0;  // over the worse rounds
  double max_excess_m = 0.0;
};

struct MonteCarlo {
  Way estimated, oracle, common, no_offsets, simple;
  AgainstSimple against_simple;
};

// `runs` seeded runs of `anchors` anchors (>= 4), `samples` measurements per pair.
MonteCarlo dwm1001_monte_carlo(int anchors, int runs, int samples, std::uint64_t seed);

}  // namespace uwb::study::testing
