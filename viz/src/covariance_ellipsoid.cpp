#include "uwb/viz/covariance_ellipsoid.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace uwb::viz {

std::optional<Ellipsoid> covariance_ellipsoid(const Eigen::Matrix3d& covariance, double sigmas) {
  if (!covariance.allFinite() || !std::isfinite(sigmas)) return std::nullopt;
  const Eigen::Matrix3d symmetric = 0.5 * (covariance + covariance.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(symmetric);
  if (eigen.info() != Eigen::Success) return std::nullopt;
  Eigen::Matrix3d axes = eigen.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);  // a rotation, not a reflection
  Ellipsoid e;
  for (int i = 0; i < 3; ++i)
    e.diameters[i] = std::max(kMinEllipsoidDiameterM, 2.0 * sigmas * std::sqrt(std::max(0.0, eigen.eigenvalues()[i])));
  e.orientation = Eigen::Quaterniond(axes).normalized();
  return e;
}

}  // namespace uwb::viz
