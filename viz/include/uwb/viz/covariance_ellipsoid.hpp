// The confidence ellipsoid of a 3x3 position covariance, as an RViz SPHERE marker wants it: the
// diameters along its own axes (Marker.scale) and the rotation of those axes into the map frame
// (Marker.pose.orientation).
#pragma once

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace uwb::viz {

// Diameters below this are raised to it: a coordinate the gauge or a fixed anchor pins has
// variance 0, and RViz warns about (and may not draw) a marker scaled 0 on an axis.
inline constexpr double kMinEllipsoidDiameterM = 0.002;

struct Ellipsoid {
  Eigen::Vector3d diameters = Eigen::Vector3d::Zero();       // metres, along the axes below
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // axes -> map frame (unit)
};

// The `sigmas`-sigma ellipsoid: diameters 2 * sigmas * sqrt(eigenvalue) (at least
// kMinEllipsoidDiameterM; the small negative eigenvalues of rounding count as 0) along the
// eigenvectors, the orientation being the proper rotation whose columns are those eigenvectors,
// in the order of the eigenvalues (smallest first). The covariance is symmetrised first. nullopt
// when it is not finite.
std::optional<Ellipsoid> covariance_ellipsoid(const Eigen::Matrix3d& covariance, double sigmas);

}  // namespace uwb::viz
