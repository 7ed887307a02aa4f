#include "uwb/propagation/odometry.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>

namespace uwb::propagation {

namespace {

Eigen::Matrix2d xy_block(const std::array<double, 36>& c) {
  Eigen::Matrix2d m;
  m << c[0], c[1], c[6], c[7];
  return 0.5 * (m + m.transpose());
}

bool finite(const OdometryPose& p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  for (double v : {p.covariance[0], p.covariance[1], p.covariance[6], p.covariance[7]})
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

std::optional<OdometryIncrement> increment_between(std::uint16_t anchor_id, const OdometryPose& from,
                                                   const OdometryPose& to, double floor_sigma_m,
                                                   std::string* reason) {
  auto refuse = [&](const char* why) -> std::optional<OdometryIncrement> {
    if (reason) *reason = why;
    return std::nullopt;
  };
  if (!std::isfinite(floor_sigma_m) || floor_sigma_m < 0.0) return refuse("floor_sigma_m must be finite and >= 0");
  if (!finite(from) || !finite(to)) return refuse("odometry pose or covariance is not finite");
  OdometryIncrement inc;
  inc.anchor_id = anchor_id;
  inc.displacement = Eigen::Vector2d(to.x - from.x, to.y - from.y);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(xy_block(to.covariance) - xy_block(from.covariance));
  const double floor = floor_sigma_m * floor_sigma_m;
  const Eigen::Vector2d values = eig.eigenvalues().cwiseMax(floor);
  inc.covariance = eig.eigenvectors() * values.asDiagonal() * eig.eigenvectors().transpose();
  return inc;
}

}  // namespace uwb::propagation
