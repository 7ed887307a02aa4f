// Closed-form initial fix: weighted least squares on differences of squared ranges.
//   |a_i|^2 - 2 a_i.p + |p|^2 = d_i^2   =>   2 a_i.p - s = |a_i|^2 - d_i^2,  s = |p|^2 free,
// and eliminating s centres every row on the weighted mean. Weights 1 / var(d_i^2) ~ 1/(d^2
// sigma^2). In 2-D the known z = tag_height moves to the right-hand side and only x, y are solved.
#pragma once

#include <algorithm>

#include "range_set.hpp"
#include "spd_inverse.hpp"

namespace uwb::localization::detail {

// Fills p (map frame) and returns true; false when the anchors (less `skip`, -1 = none) leave the
// linear system singular: coplanar in 3-D, collinear in 2-D, or fewer than D + 1 of them.
template <int D>
bool linear_fix(const RangeSet& set, int skip, double tag_height, Eigen::Vector3d& p) noexcept {
  using VecD = Eigen::Matrix<double, D, 1>;
  using MatD = Eigen::Matrix<double, D, D>;
  if (set.count - (skip >= 0 ? 1 : 0) < D + 1) return false;
  const Eigen::Vector3d origin = set.anchor[skip == 0 ? 1 : 0];
  const double height = tag_height - origin.z();

  double sum_w = 0.0;
  double sum_wb = 0.0;
  VecD sum_wa = VecD::Zero();
  VecD sum_wab = VecD::Zero();
  MatD sum_waa = MatD::Zero();
  for (int i = 0; i < set.count; ++i) {
    if (i == skip) continue;
    const Eigen::Vector3d a = set.anchor[i] - origin;
    const double d2 = set.distance[i] * set.distance[i];
    double b = a.squaredNorm() - d2;
    if constexpr (D == 2) b -= 2.0 * a.z() * height;
    const double w = 1.0 / (std::max(d2, 1e-2) * set.range_variance[i]);
    const VecD ad = a.template head<D>();
    sum_w += w;
    sum_wb += w * b;
    sum_wa += w * ad;
    sum_wab += (w * b) * ad;
    sum_waa.noalias() += w * ad * ad.transpose();
  }
  const VecD mean_a = sum_wa / sum_w;
  const double mean_b = sum_wb / sum_w;
  const MatD scatter = sum_waa - sum_w * mean_a * mean_a.transpose();
  const VecD rhs = 0.5 * (sum_wab - sum_w * mean_b * mean_a);

  MatD inverse;
  if (!spd_inverse(scatter, inverse)) return false;
  const VecD solution = inverse * rhs;
  p = origin;
  p.template head<D>() += solution;
  if constexpr (D == 2) p.z() = tag_height;
  return p.allFinite();
}

}  // namespace uwb::localization::detail
