// Odometry input of the propagator, as plain data taken from nav_msgs/msg/Odometry.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace uwb::propagation {

// A robot's displacement since its previous odometry sample, in its odometry frame (planar:
// x, y), with the covariance of that displacement.
struct OdometryIncrement {
  std::uint16_t anchor_id = 0;  // the anchor the robot carries
  Eigen::Vector2d displacement = Eigen::Vector2d::Zero();  // metres
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();    // m^2
};

// The fields of one nav_msgs/msg/Odometry the propagator needs: pose.pose.position.x/.y and
// pose.covariance (6x6 row-major over x, y, z, roll, pitch, yaw; m^2 for the position block).
struct OdometryPose {
  double x = 0.0;
  double y = 0.0;
  std::array<double, 36> covariance{};
};

// The increment between two consecutive odometry messages of one robot. The covariance is the
// growth of the pose's xy covariance (odometry covariance accumulates), clipped to positive
// semi-definite and floored at floor_sigma_m^2 per axis, since many drivers publish a constant
// or zero covariance. nullopt with `reason` set on non-finite input or a negative floor.
std::optional<OdometryIncrement> increment_between(std::uint16_t anchor_id, const OdometryPose& from,
                                                   const OdometryPose& to, double floor_sigma_m,
                                                   std::string* reason = nullptr);

}  // namespace uwb::propagation
