// The paper's planar gauge (anchor 0 at the origin, anchor 1 on +x, anchor 2 at +y) as a rigid
// transform, so that points other than the anchors (tags, propagated anchors) can be moved into
// it, and covariances with them.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace uwb::propagation {

// p_gauge.xy = [ (p - origin).xy . x_axis , mirror * (p - origin).xy . y_axis ]; z unchanged.
struct PlanarGauge {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  Eigen::Vector2d x_axis = Eigen::Vector2d::UnitX();  // unit
  double mirror = 1.0;                                // +1 or -1 (y flipped)

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const;
  Eigen::Matrix2d linear() const;  // d(gauge xy) / d(p xy)
};

// The gauge of `anchors` (xy used): nullopt with fewer than 3 anchors, anchor 1 on anchor 0, or
// anchor 2 on the line through them (within 1e-9 m).
std::optional<PlanarGauge> planar_gauge(const std::vector<Eigen::Vector3d>& anchors);

// Moves anchors with their joint xy covariance (2N x 2N, anchor-major) into their own gauge:
// the mean is the gauge of the positions, the covariance goes through the Jacobian of that map
// (central differences). Returns false (outputs untouched) when the gauge is undefined.
bool to_planar_gauge(const std::vector<Eigen::Vector3d>& anchors, const Eigen::MatrixXd& covariance_xy,
                     std::vector<Eigen::Vector3d>& gauge_positions, Eigen::MatrixXd& gauge_covariance_xy);

}  // namespace uwb::propagation
