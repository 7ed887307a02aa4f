#include "geometry_checks.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace uwb::calibration::detail {

double weakest_extent(const std::vector<Eigen::Vector3d>& points, int dims) {
  if (points.empty()) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    Eigen::Vector3d d = p - mean;
    if (dims == 2) d.z() = 0.0;
    scatter += d * d.transpose();
  }
  double lambda;
  if (dims == 2) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(scatter.topLeftCorner<2, 2>(), Eigen::EigenvaluesOnly);
    lambda = es.eigenvalues()(0);
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(scatter, Eigen::EigenvaluesOnly);
    lambda = es.eigenvalues()(0);
  }
  return std::sqrt(std::max(lambda, 0.0) / static_cast<double>(points.size()));
}

}  // namespace uwb::calibration::detail
