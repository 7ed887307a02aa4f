// Escaping local minima where single anchors are stuck (typically held there by NLOS ranges):
// each suspect anchor is tried at every point where two of its range circles (2-D) or three of
// its range spheres (3-D) meet, the others held, and moved to the candidate with the lowest
// robust cost of its own ranges when that beats where it is.
#pragma once

#include "frame_model.hpp"
#include "measurements.hpp"
#include "robust_loss.hpp"

#include <Eigen/Core>

#include <vector>

namespace uwb::calibration::detail {

struct RelocalizationWorkspace {
  std::vector<std::vector<int>> by_anchor;  // measurement indices per anchor
  std::vector<Eigen::Vector3d> candidates;
};

// Moves (in place) the anchors listed in `suspects`; returns how many moved.
int relocalize_anchors(const FrameModel& frame, const std::vector<Measurement>& meas, const LossSpec& loss,
                       double bias, const std::vector<int>& suspects, std::vector<Eigen::Vector3d>& positions,
                       RelocalizationWorkspace& ws);

}  // namespace uwb::calibration::detail
