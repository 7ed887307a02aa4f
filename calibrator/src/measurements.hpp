// Cleaned, indexed range measurements with the sigma each is weighted by.
#pragma once

#include "uwb/calibration/types.hpp"

#include <string>
#include <vector>

namespace uwb::calibration::detail {

struct Measurement {
  int i = 0;  // anchor indices (calibration order)
  int j = 0;
  double d = 0.0;       // metres
  double stddev = 0.0;  // reported sample SD (0 = unknown)
  int samples = 1;
  double sigma = 1.0;   // standard deviation the residual is divided by
};

struct MeasurementSet {
  std::vector<Measurement> list;
  InputCounts counts;
  bool any_stddev_known = false;
};

// Drops self, unknown-id and absurd ranges (counted). Duplicate anchor ids are refused.
bool clean_ranges(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                  double max_range_m, MeasurementSet& out, std::string& reason);

// Robust weighting: each reported SD is shrunk toward the median SD of the round
// (sigma_prior_dof pseudo-samples), divided by sqrt(samples) and floored at min_sigma_m; unknown
// SDs use default_sigma_m / sqrt(samples); then systematic_sigma_m is added in quadrature.
void assign_robust_sigmas(MeasurementSet& set, const Options& options);

// Paper weighting: every range has sigma 1 (plain least squares).
void assign_unit_sigmas(MeasurementSet& set);

}  // namespace uwb::calibration::detail
