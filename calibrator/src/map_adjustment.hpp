// One Bayesian update of a MapBelief: a joint adjustment (Ceres) of the belief as a Gaussian prior
// with tag updates (each with its position as a nuisance parameter, and one offset per tag) and
// inter-anchor ranges; the posterior over theta is the adjustment's marginal (ceres::Covariance on
// the anchors' blocks, which marginalises the nuisance parameters).
#pragma once

#include "map_belief.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace uwb::calibration::detail {

struct WindowRange {
  int anchor = 0;          // index into the belief's anchors
  double distance_m = 0.0;
  double sigma_m = 0.0;    // with the systematic part
};

struct WindowUpdate {
  std::uint16_t tag = 0;
  double stamp_s = 0.0;
  std::vector<WindowRange> ranges;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // the fix on the map when it was added
  double offset_start_m = 0.0;                      // ... and its tag offset
};

struct WindowPair {
  int i = 0, j = 0;  // anchor indices
  double distance_m = 0.0;
  double sigma_m = 0.0;
};

struct AdjustmentReport {
  bool ok = false;
  std::string reason;
  std::size_t ranges = 0;
  std::size_t discounted = 0;
  double residual_rms_m = 0.0;
};

// Updates `belief` (mean and covariance) in place when it succeeds; leaves it when it fails.
AdjustmentReport adjust(MapBelief& belief, const std::vector<WindowUpdate>& updates,
                        const std::vector<WindowPair>& pairs, const RefinerOptions& options);

}  // namespace uwb::calibration::detail
