// The map frame of the calibrator, computed from true anchor positions, so truth can be compared
// with what the calibrator publishes (docs/interfaces.md, "The map frame"): the first anchor at
// the origin, the second on +x, the third at +y (2-D: a rotation about z and a shift in x, y —
// z stays as it is, the calibrator takes it from the mounting heights; 3-D: the third in the
// xy-plane at +y, the fourth at +z). Mirror images are part of the gauge.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace uwb::launch {

struct GaugeFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // orthogonal; may be a reflection
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();        // world point that maps to the origin

  Eigen::Vector3d to_map(const Eigen::Vector3d& world) const { return rotation * (world - origin); }
  Eigen::Vector3d to_world(const Eigen::Vector3d& map) const { return rotation.transpose() * map + origin; }
};

// `anchors` in calibration order (true world positions); `dimensions` 2 or 3.
// nullopt when the first anchors are degenerate (coincident, collinear) or too few.
std::optional<GaugeFrame> gauge_frame(const std::vector<Eigen::Vector3d>& anchors, int dimensions);

// The error measure of a dimension: horizontal distance in 2-D, full distance in 3-D.
double position_error(const Eigen::Vector3d& estimate, const Eigen::Vector3d& truth, int dimensions);

}  // namespace uwb::launch
