// Eigen <-> message field conversions every node needs.
#pragma once

#include <array>

#include <Eigen/Core>

#include <geometry_msgs/msg/Point.h>

namespace uwb::dds {

inline geometry_msgs::msg::Point to_point(const Eigen::Vector3d& v) {
  geometry_msgs::msg::Point p;
  p.x(v.x());
  p.y(v.y());
  p.z(v.z());
  return p;
}

inline Eigen::Vector3d to_vector(const geometry_msgs::msg::Point& p) { return {p.x(), p.y(), p.z()}; }

// Row-major 3x3, as Anchor.covariance and TagFix.covariance carry it.
inline std::array<double, 9> to_row_major(const Eigen::Matrix3d& m) {
  std::array<double, 9> a{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a[static_cast<size_t>(3 * r + c)] = m(r, c);
  return a;
}

inline Eigen::Matrix3d from_row_major(const std::array<double, 9>& a) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = a[static_cast<size_t>(3 * r + c)];
  return m;
}

}  // namespace uwb::dds
