// The simple fit every calibrated map is measured against: plain least squares, all ranges equally
// weighted, no robust loss, with or without one common range bias.
#pragma once

#include "uwb/calibration/types.hpp"

namespace uwb::test {

inline calibration::Options least_squares(bool with_bias) {
  calibration::Options o;
  o.loss = calibration::Loss::Trivial;
  o.estimate_bias = with_bias;
  o.systematic_sigma_m = 1.0;    // dominates every sample SD: equal weights
  o.max_position_sigma_m = 1e3;  // (its covariance is in units of that 1 m)
  return o;
}

}  // namespace uwb::test
