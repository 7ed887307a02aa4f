// The heading of a shared odometry frame in the map frame, from two consecutive calibrations and
// the odometry in between.
//
// The map frame is the gauge of the anchors at each calibration, so it moves: with t and R(g)
// taking the previous map frame to the current one and R(b) the odometry frame into the current
// map frame, every anchor i gives  current_i = t + R(g) previous_i + R(b) displacement_i.
// That is linear in (t, cos g, sin g, cos b, sin b): six unknowns, two equations per anchor,
// solved by weighted least squares. b is only observable from how differently the robots moved
// (a common displacement is absorbed by t); the returned sigma says how well.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace uwb::propagation {

struct HeadingFit {
  bool ok = false;
  std::string reason;             // why not, when !ok
  double heading_rad = 0.0;       // b: odometry frame -> current map frame
  double heading_sigma_rad = 0.0;
  double frame_rotation_rad = 0.0;  // g: previous map frame -> current map frame
};

// previous, current: xy of the same anchors in the previous and current map frame; displacement:
// each robot's odometry since the previous calibration (shared odometry frame); sigma_m: the
// 1-sigma per-coordinate error of each anchor's equation. Needs >= 3 anchors, all sizes equal.
HeadingFit fit_heading(const std::vector<Eigen::Vector2d>& previous,
                       const std::vector<Eigen::Vector2d>& current,
                       const std::vector<Eigen::Vector2d>& displacement,
                       const std::vector<double>& sigma_m);

// The frame rotation alone (2-D Procrustes of previous onto current, equal weights), for when the
// heading is not observable. nullopt-like: ok false when the anchors coincide.
HeadingFit fit_frame_rotation(const std::vector<Eigen::Vector2d>& previous,
                              const std::vector<Eigen::Vector2d>& current);

}  // namespace uwb::propagation
