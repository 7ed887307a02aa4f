#include "uwb/localization/shape_covariance.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace uwb::localization {
namespace {

constexpr double kZeroVariance = 1e-15;  // m^2: a coordinate the gauge fixes is exactly 0
constexpr double kOnAxis = 1e-6;          // m: how far from its axis a gauge anchor may be

bool fixed_coordinate(const Eigen::Matrix3d& c, int k) { return std::abs(c(k, k)) <= kZeroVariance; }

bool pinned(const MapAnchor& a) { return a.covariance.cwiseAbs().maxCoeff() <= kZeroVariance; }

// The rigid motions at the anchors (dims coordinates each): translations, then rotations about
// the centroid (one in 2-D, three in 3-D).
Eigen::MatrixXd rigid_motions(const std::vector<MapAnchor>& anchors, int dims) {
  const int n = static_cast<int>(anchors.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& a : anchors) centroid += a.position / n;
  const int r = dims == 2 ? 3 : 6;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(dims * n, r);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = anchors[static_cast<std::size_t>(i)].position - centroid;
    g.block(dims * i, 0, dims, dims).setIdentity();
    if (dims == 2) {
      g.block<2, 1>(2 * i, 2) << -p.y(), p.x();
      continue;
    }
    for (int axis = 0; axis < 3; ++axis)
      g.block<3, 1>(3 * i, 3 + axis) = Eigen::Vector3d::Unit(axis).cross(p);
  }
  return g;
}

// The coordinates the gauge fixes: anchor 0's, anchor 1's off its axis, (3-D) anchor 2's z.
std::vector<int> gauge_coordinates(int dims) {
  if (dims == 2) return {0, 1, 3};
  return {0, 1, 2, 4, 5, 8};
}

// A = I - G (K G)^-1 K: an error about the best-fit frame -> the same error seen in the gauge.
// nullopt when the gauge's anchors do not fix the frame (anchors 0-2 on one line).
std::optional<Eigen::MatrixXd> to_gauge(const std::vector<MapAnchor>& anchors, int dims) {
  const Eigen::MatrixXd g = rigid_motions(anchors, dims);
  const std::vector<int> k = gauge_coordinates(dims);
  Eigen::MatrixXd kg(static_cast<int>(k.size()), g.cols());
  for (std::size_t row = 0; row < k.size(); ++row) kg.row(static_cast<int>(row)) = g.row(k[row]);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(kg);
  if (lu.rank() < kg.cols()) return std::nullopt;
  const Eigen::MatrixXd t = g * lu.inverse();
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(g.rows(), g.rows());
  for (std::size_t col = 0; col < k.size(); ++col) a.col(k[col]) -= t.col(static_cast<int>(col));
  return a;
}

// min |M s - c| over s >= 0, by coordinate descent on the normal equations (n is small).
Eigen::VectorXd nonnegative_least_squares(const Eigen::MatrixXd& m, const Eigen::VectorXd& c) {
  const Eigen::MatrixXd h = m.transpose() * m;
  const Eigen::VectorXd b = m.transpose() * c;
  Eigen::VectorXd s = Eigen::VectorXd::Zero(m.cols());
  for (int sweep = 0; sweep < 500; ++sweep) {
    double change = 0.0;
    for (int j = 0; j < s.size(); ++j) {
      if (h(j, j) <= 0.0) continue;
      const double next = std::max(0.0, s(j) - (h.row(j).dot(s) - b(j)) / h(j, j));
      change = std::max(change, std::abs(next - s(j)));
      s(j) = next;
    }
    if (change <= 1e-9 * std::max(s.maxCoeff(), 1e-12)) break;
  }
  return s;
}

}  // namespace

int gauge_dimensions(const std::vector<MapAnchor>& anchors) {
  if (anchors.size() < 3 || !pinned(anchors[0])) return 0;
  for (const MapAnchor& a : anchors)
    if (a.is_fixed) return 0;
  const MapAnchor& a0 = anchors[0];
  const MapAnchor& a1 = anchors[1];
  if (a0.position.head<2>().norm() > kOnAxis || std::abs(a1.position.y()) > kOnAxis) return 0;
  if (fixed_coordinate(a1.covariance, 0) || !fixed_coordinate(a1.covariance, 1)) return 0;
  bool plane = false, height = false;
  for (std::size_t i = 2; i < anchors.size(); ++i) {
    const Eigen::Matrix3d& c = anchors[i].covariance;
    plane = plane || (!fixed_coordinate(c, 0) && !fixed_coordinate(c, 1));
    height = height || !fixed_coordinate(c, 2);
  }
  if (!plane) return 0;
  // A planar solve's z (heights, or a near-planar 3-D round's) may carry its own variance.
  if (!height || !fixed_coordinate(a1.covariance, 2)) return 2;
  const MapAnchor& a2 = anchors[2];
  const bool in_gauge = anchors.size() >= 4 && std::abs(a0.position.z()) <= kOnAxis &&
                        std::abs(a1.position.z()) <= kOnAxis && std::abs(a2.position.z()) <= kOnAxis &&
                        fixed_coordinate(a2.covariance, 2);
  return in_gauge ? 3 : 0;
}

std::optional<std::vector<Eigen::Matrix3d>> shape_covariances(const std::vector<MapAnchor>& anchors) {
  const int dims = gauge_dimensions(anchors);
  if (dims == 0) return std::nullopt;
  const int n = static_cast<int>(anchors.size());
  const std::optional<Eigen::MatrixXd> gauge = to_gauge(anchors, dims);
  if (!gauge) return std::nullopt;
  const Eigen::MatrixXd& a = *gauge;
  // One row per entry (r <= c) of each anchor's block: sum_j s_j^2 (A_ij A_ij^T)(r, c) = C_i(r, c).
  const int entries = dims * (dims + 1) / 2;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n * entries, n);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(n * entries);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Eigen::MatrixXd aij = a.block(dims * i, dims * j, dims, dims);
      const Eigen::MatrixXd spread = aij * aij.transpose();  // what s_j^2 adds to anchor i's block
      int row = i * entries;
      for (int r = 0; r < dims; ++r)
        for (int k = r; k < dims; ++k, ++row) {
          const double w = r == k ? 1.0 : std::sqrt(2.0);  // the Frobenius norm of the block
          m(row, j) = w * spread(r, k);
          if (j == 0) c(row) = w * anchors[static_cast<std::size_t>(i)].covariance(r, k);
        }
    }
  const Eigen::VectorXd s = nonnegative_least_squares(m, c);
  if (!s.allFinite() || !(s.maxCoeff() > 0.0)) return std::nullopt;
  std::vector<Eigen::Matrix3d> out(anchors.size(), Eigen::Matrix3d::Zero());
  for (int j = 0; j < n; ++j) {
    Eigen::Matrix3d& cj = out[static_cast<std::size_t>(j)];
    cj.topLeftCorner(dims, dims).diagonal().setConstant(s(j));
    if (dims == 2) cj(2, 2) = anchors[static_cast<std::size_t>(j)].covariance(2, 2);  // the heights' own
  }
  return out;
}

}  // namespace uwb::localization
