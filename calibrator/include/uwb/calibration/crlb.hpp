// Cramer-Rao bound of the anchor positions in the map frame.
#pragma once

#include "uwb/calibration/types.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace uwb::calibration {

// One independent range measurement with the standard deviation of its error. List i->j and
// j->i separately when both are measured.
struct RangeSigma {
  std::uint16_t from = 0;
  std::uint16_t to = 0;
  double sigma_m = 0.0;
};

struct CrlbResult {
  bool ok = false;
  std::string reason;
  std::vector<Eigen::Matrix3d> covariance;  // per anchor, map frame, m^2 (0 for fixed coordinates)
  double trace_m2 = 0.0;                    // sum of the traces: the bound on the summed squared error
  double rms_per_anchor_m = 0.0;            // sqrt(trace_m2 / anchors)
  double bias_variance_m2 = 0.0;            // when with_bias
};

// `true_positions` (one per anchor, in `anchors` order) in any frame for a deployment without
// fixed anchors, or in the fixed anchors' frame otherwise; they are moved into the map frame
// (see to_map_frame) before the Fisher information over the frame's free coordinates (and the
// bias when with_bias) is built and inverted.
CrlbResult crlb(const std::vector<AnchorSpec>& anchors,
                const std::vector<Eigen::Vector3d>& true_positions,
                const std::vector<RangeSigma>& ranges, int dimensions, bool with_bias = false);

}  // namespace uwb::calibration
