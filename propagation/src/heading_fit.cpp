#include "uwb/propagation/heading_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <cmath>

namespace uwb::propagation {

HeadingFit fit_heading(const std::vector<Eigen::Vector2d>& previous,
                       const std::vector<Eigen::Vector2d>& current,
                       const std::vector<Eigen::Vector2d>& displacement,
                       const std::vector<double>& sigma_m) {
  HeadingFit fit;
  const std::size_t n = previous.size();
  if (n < 3) {
    fit.reason = "needs at least 3 anchors";
    return fit;
  }
  if (current.size() != n || displacement.size() != n || sigma_m.size() != n) {
    fit.reason = "inputs differ in size";
    return fit;
  }
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  Matrix6d normal = Matrix6d::Zero();
  Vector6d rhs = Vector6d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double s = sigma_m[i];
    if (!(s > 0.0) || !std::isfinite(s) || !previous[i].allFinite() || !current[i].allFinite() ||
        !displacement[i].allFinite()) {
      fit.reason = "non-finite input or sigma <= 0";
      return fit;
    }
    const double w = 1.0 / (s * s);
    const Eigen::Vector2d& p = previous[i];
    const Eigen::Vector2d& d = displacement[i];
    Eigen::Matrix<double, 2, 6> a;
    a << 1, 0, p.x(), -p.y(), d.x(), -d.y(),
         0, 1, p.y(), p.x(), d.y(), d.x();
    normal += w * a.transpose() * a;
    rhs += w * a.transpose() * current[i];
  }
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(normal);
  const double top = eig.eigenvalues().maxCoeff();
  if (!(eig.eigenvalues().minCoeff() > 1e-12 * top)) {
    fit.reason = "heading unobservable: the robots moved alike (or the anchors coincide)";
    return fit;
  }
  const Matrix6d cov = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
                       eig.eigenvectors().transpose();
  const Vector6d x = cov * rhs;
  const double r = std::hypot(x(4), x(5));
  if (!(r > 1e-9)) {
    fit.reason = "heading unobservable: no rotation fits the odometry";
    return fit;
  }
  const Eigen::Vector2d tangent(-x(5) / r, x(4) / r);
  const double var = tangent.dot(cov.block<2, 2>(4, 4) * tangent) / (r * r);
  fit.ok = true;
  fit.heading_rad = std::atan2(x(5), x(4));
  fit.heading_sigma_rad = std::sqrt(var);
  fit.frame_rotation_rad = std::atan2(x(3), x(2));
  return fit;
}

HeadingFit fit_frame_rotation(const std::vector<Eigen::Vector2d>& previous,
                              const std::vector<Eigen::Vector2d>& current) {
  HeadingFit fit;
  if (previous.size() != current.size() || previous.empty()) {
    fit.reason = "inputs differ in size or are empty";
    return fit;
  }
  Eigen::Vector2d mp = Eigen::Vector2d::Zero(), mc = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < previous.size(); ++i) {
    mp += previous[i];
    mc += current[i];
  }
  mp /= static_cast<double>(previous.size());
  mc /= static_cast<double>(previous.size());
  double dot = 0.0, cross = 0.0;
  for (std::size_t i = 0; i < previous.size(); ++i) {
    const Eigen::Vector2d a = previous[i] - mp, b = current[i] - mc;
    dot += a.dot(b);
    cross += a.x() * b.y() - a.y() * b.x();
  }
  if (!(std::hypot(dot, cross) > 1e-12)) {
    fit.reason = "anchors coincide";
    return fit;
  }
  fit.ok = true;
  fit.frame_rotation_rad = std::atan2(cross, dot);
  return fit;
}

}  // namespace uwb::propagation
