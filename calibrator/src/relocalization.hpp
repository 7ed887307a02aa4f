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

struct CandidatePlace {
  double cost = 0.0;  // robust cost of the anchor's own ranges there, the others held
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct RelocalizationWorkspace {
  std::vector<std::vector<int>> by_anchor;  // measurement indices per anchor
  std::vector<CandidatePlace> candidates;   // cheapest first
};

// Every place where two of anchor k's range circles (2-D) or three of its spheres (3-D, among its
// nearest partners) meet, the other anchors at `positions`, into ws.candidates, cheapest first;
// none for an anchor the frame fixes.
void candidate_places(const FrameModel& frame, const std::vector<Measurement>& meas, const LossSpec& loss,
                      double bias, int k, const std::vector<Eigen::Vector3d>& positions, RelocalizationWorkspace& ws);

// Moves (in place) the anchors listed in `suspects`; returns how many moved.
int relocalize_anchors(const FrameModel& frame, const std::vector<Measurement>& meas, const LossSpec& loss,
                       double bias, const std::vector<int>& suspects, std::vector<Eigen::Vector3d>& positions,
                       RelocalizationWorkspace& ws);

}  // namespace uwb::calibration::detail
