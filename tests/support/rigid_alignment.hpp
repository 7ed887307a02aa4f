// How far a map is from the truth when its frame is not the truth's: the mean distance of the
// points after the best 2-D alignment of `map` onto `truth` (Kabsch: the rotation, and with
// allow_mirror the reflection too, plus the translation that minimise the squared distances).
// Header-only; Eigen only.
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace uwb::test {

inline double aligned_error_2d(const std::vector<Eigen::Vector2d>& map, const std::vector<Eigen::Vector2d>& truth,
                               bool allow_mirror) {
  const auto n = static_cast<Eigen::Index>(map.size());
  Eigen::Matrix2Xd p(2, n), t(2, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    p.col(i) = map[static_cast<std::size_t>(i)];
    t.col(i) = truth[static_cast<std::size_t>(i)];
  }
  p.colwise() -= Eigen::Vector2d(p.rowwise().mean());
  t.colwise() -= Eigen::Vector2d(t.rowwise().mean());
  // R = U diag(1, s) V^T maximises trace(R p t^T); s = -1 keeps it a proper rotation.
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(t * p.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d fix = Eigen::Matrix2d::Identity();
  if (!allow_mirror && (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) fix(1, 1) = -1.0;
  return ((svd.matrixU() * fix * svd.matrixV().transpose() * p) - t).colwise().norm().mean();
}

// The best 2-D rigid motion (rotation R, translation t: truth ~ R map + t) of `map` onto `truth`.
struct Rigid2d {
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
  Eigen::Vector2d apply(const Eigen::Vector2d& p) const { return rotation * p + translation; }
};

inline Rigid2d rigid_alignment_2d(const std::vector<Eigen::Vector2d>& map, const std::vector<Eigen::Vector2d>& truth) {
  Eigen::Vector2d pm = Eigen::Vector2d::Zero(), tm = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < map.size(); ++i) {
    pm += map[i] / static_cast<double>(map.size());
    tm += truth[i] / static_cast<double>(map.size());
  }
  Eigen::Matrix2d cross = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < map.size(); ++i) cross += (truth[i] - tm) * (map[i] - pm).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d fix = Eigen::Matrix2d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) fix(1, 1) = -1.0;
  Rigid2d r;
  r.rotation = svd.matrixU() * fix * svd.matrixV().transpose();
  r.translation = tm - r.rotation * pm;
  return r;
}

}  // namespace uwb::test
