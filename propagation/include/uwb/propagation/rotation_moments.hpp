// Moments of a planar rotation R(b) by an uncertain angle b ~ N(mean, variance): what a
// displacement measured in a frame of uncertain heading looks like in the map frame.
#pragma once

#include <Eigen/Core>

namespace uwb::propagation {

Eigen::Matrix2d rotation(double angle_rad);

// E[R(b)] = exp(-variance / 2) R(mean). variance = +inf gives 0 (heading unknown).
Eigen::Matrix2d expected_rotation(double mean_rad, double variance_rad2);

// E[R(b) M R(b)^T] for any 2x2 M: its trace and antisymmetric parts are invariant, its symmetric
// traceless part turns by 2b, so that part is scaled by exp(-2 variance).
Eigen::Matrix2d expected_rotated(const Eigen::Matrix2d& m, double mean_rad, double variance_rad2);

// Angle wrapped into (-pi, pi].
double wrap_angle(double angle_rad);

}  // namespace uwb::propagation
