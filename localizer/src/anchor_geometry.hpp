// Shape of the anchor set: its centroid and the normal of its best-fit plane (3-D) or, in the
// xy-plane, of its best-fit line (2-D); degenerate when the anchors lie on that plane / line.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "range_set.hpp"
#include "spd_inverse.hpp"

namespace uwb::localization::detail {

struct AnchorGeometry {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit; z = 0 in 2-D
  bool degenerate = true;  // thickness below 1e-4 of the extent (or fewer than D + 1 anchors)
};

template <int D>
AnchorGeometry anchor_geometry(const RangeSet& set, int skip) noexcept {
  AnchorGeometry g;
  const int n = set.count - (skip >= 0 ? 1 : 0);
  if (n < D + 1) return g;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < set.count; ++i) {
    if (i != skip) sum += set.anchor[i];
  }
  g.centroid = sum / n;
  Eigen::Matrix<double, D, D> scatter = Eigen::Matrix<double, D, D>::Zero();
  for (int i = 0; i < set.count; ++i) {
    if (i == skip) continue;
    const Eigen::Matrix<double, D, 1> a = (set.anchor[i] - g.centroid).template head<D>();
    scatter.noalias() += a * a.transpose();
  }
  constexpr double kDegenerateRatio = 1e-8;  // eigenvalue ratio: thickness / extent < 1e-4
  if constexpr (D == 2) {
    const double xx = scatter(0, 0), xy = scatter(0, 1), yy = scatter(1, 1);
    const double half_sum = 0.5 * (xx + yy);
    const double radius = std::hypot(0.5 * (xx - yy), xy);
    const double lambda_min = half_sum - radius;
    const double lambda_max = half_sum + radius;
    // Eigenvector of lambda_min: the better conditioned of the two forms.
    Eigen::Vector2d v1(xy, lambda_min - xx);
    Eigen::Vector2d v2(lambda_min - yy, xy);
    Eigen::Vector2d v = v1.squaredNorm() >= v2.squaredNorm() ? v1 : v2;
    if (v.squaredNorm() == 0.0) v = Eigen::Vector2d::UnitY();  // isotropic: any direction
    v.normalize();
    g.normal = Eigen::Vector3d(v.x(), v.y(), 0.0);
    g.degenerate = !(lambda_max > 0.0) || lambda_min <= kDegenerateRatio * lambda_max;
  } else {
    // Normal = eigenvector of the smallest eigenvalue, by power iteration on the adjugate
    // adj(S) = sum_k (prod_{j != k} lambda_j) v_k v_k^T, which that eigenvector dominates: its
    // largest column is already the normal when the anchors are nearly coplanar.
    const Eigen::Matrix3d& a = scatter;
    Eigen::Matrix3d adj;
    adj(0, 0) = a(1, 1) * a(2, 2) - a(1, 2) * a(1, 2);
    adj(1, 1) = a(0, 0) * a(2, 2) - a(0, 2) * a(0, 2);
    adj(2, 2) = a(0, 0) * a(1, 1) - a(0, 1) * a(0, 1);
    adj(0, 1) = adj(1, 0) = a(0, 2) * a(1, 2) - a(0, 1) * a(2, 2);
    adj(0, 2) = adj(2, 0) = a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1);
    adj(1, 2) = adj(2, 1) = a(0, 1) * a(0, 2) - a(0, 0) * a(1, 2);
    Eigen::Index column = 0;
    const double largest = adj.colwise().squaredNorm().maxCoeff(&column);
    if (!(largest > 0.0)) return g;  // rank <= 1: anchors collinear (or coincident)
    Eigen::Vector3d v = adj.col(column).normalized();
    for (int k = 0; k < 2; ++k) v = times<3>(adj, v).normalized();
    g.normal = v;
    const double lambda_min = v.dot(a * v);  // Rayleigh quotient: >= the true smallest
    g.degenerate = !(a.trace() > 0.0) || lambda_min <= kDegenerateRatio * a.trace();
  }
  return g;
}

}  // namespace uwb::localization::detail
