// Closed-form inverse of a symmetric 2x2 / 3x3 matrix that must be positive definite: cofactors
// over the determinant, with the LDL^T pivots checked first. Far cheaper than Eigen's generic LLT
// at these sizes, and the inverse is what the caller needs (step and covariance).
#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace uwb::localization::detail {

// Relative size below which an LDL^T pivot counts as zero: a direction with no information.
inline constexpr double kPivotTolerance = 1e-12;

// Returns false (and leaves `inverse` unspecified) unless `a` is positive definite with every
// pivot above kPivotTolerance times its largest diagonal entry. Only the lower triangle is read.
inline bool spd_inverse(const Eigen::Matrix2d& a, Eigen::Matrix2d& inverse) noexcept {
  const double a00 = a(0, 0), a10 = a(1, 0), a11 = a(1, 1);
  const double det = a00 * a11 - a10 * a10;
  const double floor = kPivotTolerance * std::max(a00, a11);
  if (!(a00 > floor) || !(det > floor * a00)) return false;
  const double s = 1.0 / det;
  inverse << a11 * s, -a10 * s, -a10 * s, a00 * s;
  return true;
}

inline bool spd_inverse(const Eigen::Matrix3d& a, Eigen::Matrix3d& inverse) noexcept {
  const double a00 = a(0, 0), a10 = a(1, 0), a11 = a(1, 1);
  const double a20 = a(2, 0), a21 = a(2, 1), a22 = a(2, 2);
  const double floor = kPivotTolerance * std::max({a00, a11, a22});
  const double minor2 = a00 * a11 - a10 * a10;
  if (!(a00 > floor) || !(minor2 > floor * a00)) return false;
  const double c00 = a11 * a22 - a21 * a21;
  const double c10 = a20 * a21 - a10 * a22;
  const double c20 = a10 * a21 - a20 * a11;
  const double det = a00 * c00 + a10 * c10 + a20 * c20;
  if (!(det > floor * minor2)) return false;
  const double c11 = a00 * a22 - a20 * a20;
  const double c21 = a10 * a20 - a00 * a21;
  const double s = 1.0 / det;
  inverse << c00 * s, c10 * s, c20 * s,  //
      c10 * s, c11 * s, c21 * s,         //
      c20 * s, c21 * s, minor2 * s;
  return true;
}

// m * v written out (Eigen's generic product is not inlined in builds with assertions on).
template <int D>
Eigen::Matrix<double, D, 1> times(const Eigen::Matrix<double, D, D>& m,
                                  const Eigen::Matrix<double, D, 1>& v) noexcept {
  Eigen::Matrix<double, D, 1> out;
  for (int i = 0; i < D; ++i) {
    double sum = 0.0;
    for (int j = 0; j < D; ++j) sum += m(i, j) * v(j);
    out(i) = sum;
  }
  return out;
}

}  // namespace uwb::localization::detail
