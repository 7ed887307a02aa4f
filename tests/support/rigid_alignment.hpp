// How far a map is from the truth when its frame is not the truth's: the best 2-D alignment of
// `map` onto `truth` (Kabsch: the rotation, and with allow_mirror the reflection too, plus the
// translation that minimise the squared distances), and the mean distance of the points after it.
// Header-only; Eigen only.
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace uwb::test {

// x_truth = rotation * x_map + translation (rotation may be a reflection with allow_mirror).
struct Rigid2d {
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
  Eigen::Vector2d operator()(const Eigen::Vector2d& x) const { return rotation * x + translation; }
  Eigen::Vector2d inverse(const Eigen::Vector2d& x) const { return rotation.transpose() * (x - translation); }
};

inline Rigid2d best_rigid_2d(const std::vector<Eigen::Vector2d>& map, const std::vector<Eigen::Vector2d>& truth,
                             bool allow_mirror) {
  const auto n = static_cast<Eigen::Index>(map.size());
  Eigen::Matrix2Xd p(2, n), t(2, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    p.col(i) = map[static_cast<std::size_t>(i)];
    t.col(i) = truth[static_cast<std::size_t>(i)];
  }
  const Eigen::Vector2d p_mean = p.rowwise().mean(), t_mean = t.rowwise().mean();
  p.colwise() -= p_mean;
  t.colwise() -= t_mean;
  // R = U diag(1, s) V^T maximises trace(R p t^T); s = -1 keeps it a proper rotation.
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(t * p.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d fix = Eigen::Matrix2d::Identity();
  if (!allow_mirror && (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) fix(1, 1) = -1.0;
  Rigid2d r;
  r.rotation = svd.matrixU() * fix * svd.matrixV().transpose();
  r.translation = t_mean - r.rotation * p_mean;
  return r;
}

inline double aligned_error_2d(const std::vector<Eigen::Vector2d>& map, const std::vector<Eigen::Vector2d>& truth,
                               bool allow_mirror) {
  const Rigid2d r = best_rigid_2d(map, truth, allow_mirror);
  double sum = 0.0;
  for (std::size_t i = 0; i < map.size(); ++i) sum += (r(map[i]) - truth[i]).norm();
  return map.empty() ? 0.0 : sum / static_cast<double>(map.size());
}

}  // namespace uwb::test
