#include "uwb/propagation/planar_gauge.hpp"

#include <cmath>

namespace uwb::propagation {

Eigen::Vector3d PlanarGauge::apply(const Eigen::Vector3d& p) const {
  const Eigen::Vector2d d = p.head<2>() - origin;
  const Eigen::Vector2d y_axis(-x_axis.y(), x_axis.x());
  return {d.dot(x_axis), mirror * d.dot(y_axis), p.z()};
}

Eigen::Matrix2d PlanarGauge::linear() const {
  Eigen::Matrix2d m;
  m.row(0) = x_axis.transpose();
  m.row(1) = mirror * Eigen::Vector2d(-x_axis.y(), x_axis.x()).transpose();
  return m;
}

std::optional<PlanarGauge> planar_gauge(const std::vector<Eigen::Vector3d>& anchors) {
  if (anchors.size() < 3) return std::nullopt;
  const Eigen::Vector2d a0 = anchors[0].head<2>();
  const Eigen::Vector2d d1 = anchors[1].head<2>() - a0;
  const double n = d1.norm();
  if (!(n > 1e-9)) return std::nullopt;
  PlanarGauge g;
  g.origin = a0;
  g.x_axis = d1 / n;
  const Eigen::Vector2d y_axis(-g.x_axis.y(), g.x_axis.x());
  const double side = (anchors[2].head<2>() - a0).dot(y_axis);
  if (!(std::abs(side) > 1e-9)) return std::nullopt;
  g.mirror = side > 0 ? 1.0 : -1.0;
  return g;
}

namespace {

Eigen::VectorXd gauge_xy(const std::vector<Eigen::Vector3d>& anchors, const PlanarGauge& mirror_of) {
  // The mirror sign is held at the nominal one, so the map is smooth for the differences.
  auto g = planar_gauge(anchors);
  Eigen::VectorXd out(2 * static_cast<Eigen::Index>(anchors.size()));
  if (!g) g = mirror_of;
  g->mirror = mirror_of.mirror;
  for (std::size_t i = 0; i < anchors.size(); ++i)
    out.segment<2>(2 * static_cast<Eigen::Index>(i)) = g->apply(anchors[i]).head<2>();
  return out;
}

}  // namespace

bool to_planar_gauge(const std::vector<Eigen::Vector3d>& anchors, const Eigen::MatrixXd& covariance_xy,
                     std::vector<Eigen::Vector3d>& gauge_positions, Eigen::MatrixXd& gauge_covariance_xy) {
  const auto n = static_cast<Eigen::Index>(anchors.size());
  if (covariance_xy.rows() != 2 * n || covariance_xy.cols() != 2 * n) return false;
  const auto g = planar_gauge(anchors);
  if (!g) return false;
  Eigen::MatrixXd jacobian(2 * n, 2 * n);
  std::vector<Eigen::Vector3d> moved = anchors;
  constexpr double kStep = 1e-6;
  for (Eigen::Index k = 0; k < 2 * n; ++k) {
    auto& coord = moved[static_cast<std::size_t>(k / 2)](k % 2);
    const double keep = coord;
    coord = keep + kStep;
    const Eigen::VectorXd plus = gauge_xy(moved, *g);
    coord = keep - kStep;
    const Eigen::VectorXd minus = gauge_xy(moved, *g);
    coord = keep;
    jacobian.col(k) = (plus - minus) / (2.0 * kStep);
  }
  gauge_positions.resize(anchors.size());
  for (std::size_t i = 0; i < anchors.size(); ++i) gauge_positions[i] = g->apply(anchors[i]);
  gauge_covariance_xy = jacobian * covariance_xy * jacobian.transpose();
  return true;
}

}  // namespace uwb::propagation
