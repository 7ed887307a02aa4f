#include "uwb/launch/gauge_frame.hpp"

#include <Eigen/Geometry>

namespace uwb::launch {

std::optional<GaugeFrame> gauge_frame(const std::vector<Eigen::Vector3d>& a, int dimensions) {
  constexpr double kTiny = 1e-9;
  GaugeFrame g;
  if (dimensions == 2) {
    if (a.size() < 3) return std::nullopt;
    g.origin = {a[0].x(), a[0].y(), 0.0};
    Eigen::Vector2d x = (a[1] - a[0]).head<2>();
    if (x.norm() < kTiny) return std::nullopt;
    x.normalize();
    Eigen::Vector2d y(-x.y(), x.x());
    const double side = y.dot((a[2] - a[0]).head<2>());
    if (std::abs(side) < kTiny) return std::nullopt;
    if (side < 0) y = -y;
    g.rotation.setIdentity();
    g.rotation.block<1, 2>(0, 0) = x.transpose();
    g.rotation.block<1, 2>(1, 0) = y.transpose();
    return g;
  }
  if (dimensions != 3 || a.size() < 3) return std::nullopt;
  g.origin = a[0];
  Eigen::Vector3d x = a[1] - a[0];
  if (x.norm() < kTiny) return std::nullopt;
  x.normalize();
  Eigen::Vector3d y = (a[2] - a[0]) - x * x.dot(a[2] - a[0]);
  if (y.norm() < kTiny) return std::nullopt;
  y.normalize();
  Eigen::Vector3d z = x.cross(y);
  if (a.size() >= 4 && z.dot(a[3] - a[0]) < 0) z = -z;
  g.rotation.row(0) = x.transpose();
  g.rotation.row(1) = y.transpose();
  g.rotation.row(2) = z.transpose();
  return g;
}

double position_error(const Eigen::Vector3d& estimate, const Eigen::Vector3d& truth, int dimensions) {
  return dimensions == 2 ? (estimate - truth).head<2>().norm() : (estimate - truth).norm();
}

}  // namespace uwb::launch
