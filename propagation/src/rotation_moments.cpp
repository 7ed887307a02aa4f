#include "uwb/propagation/rotation_moments.hpp"

#include <cmath>

namespace uwb::propagation {

Eigen::Matrix2d rotation(double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

Eigen::Matrix2d expected_rotation(double mean_rad, double variance_rad2) {
  if (!std::isfinite(variance_rad2)) return Eigen::Matrix2d::Zero();
  return std::exp(-0.5 * variance_rad2) * rotation(mean_rad);
}

Eigen::Matrix2d expected_rotated(const Eigen::Matrix2d& m, double mean_rad, double variance_rad2) {
  const Eigen::Matrix2d sym = 0.5 * (m + m.transpose());
  const Eigen::Matrix2d anti = 0.5 * (m - m.transpose());  // commutes with every rotation
  const Eigen::Matrix2d iso = 0.5 * sym.trace() * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d traceless = sym - iso;
  const double shrink = std::isfinite(variance_rad2) ? std::exp(-2.0 * variance_rad2) : 0.0;
  const Eigen::Matrix2d r = rotation(mean_rad);
  return iso + anti + shrink * (r * traceless * r.transpose());
}

double wrap_angle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

}  // namespace uwb::propagation
