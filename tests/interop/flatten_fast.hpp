// Leaves (leaves.hpp) of the fastddsgen C++ message types, field by field in IDL order.
#pragma once

#include <string>

#include <builtin_interfaces/msg/Duration.h>
#include <builtin_interfaces/msg/Time.h>
#include <geometry_msgs/msg/Point.h>
#include <geometry_msgs/msg/Pose.h>
#include <geometry_msgs/msg/PoseWithCovariance.h>
#include <geometry_msgs/msg/PoseWithCovarianceStamped.h>
#include <geometry_msgs/msg/Quaternion.h>
#include <geometry_msgs/msg/Transform.h>
#include <geometry_msgs/msg/TransformStamped.h>
#include <geometry_msgs/msg/Vector3.h>
#include <sensor_msgs/msg/CompressedImage.h>
#include <std_msgs/msg/ColorRGBA.h>
#include <std_msgs/msg/Header.h>
#include <tf2_msgs/msg/TFMessage.h>
#include <uwb_msgs/msg/Anchor.h>
#include <uwb_msgs/msg/AnchorMap.h>
#include <uwb_msgs/msg/CalibrationCommand.h>
#include <uwb_msgs/msg/CalibrationStatus.h>
#include <uwb_msgs/msg/Range.h>
#include <uwb_msgs/msg/RangeArray.h>
#include <uwb_msgs/msg/TagFix.h>
#include <visualization_msgs/msg/Marker.h>
#include <visualization_msgs/msg/MarkerArray.h>
#include <visualization_msgs/msg/MeshFile.h>
#include <visualization_msgs/msg/UVCoordinate.h>

#include "leaves.hpp"

namespace uwb::interop {

// `at` is the path of the message inside the top-level one ("" at the top).
void flatten(const builtin_interfaces::msg::Time& m, const std::string& at, Leaves& out);
void flatten(const std_msgs::msg::Header& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs::msg::Point& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs::msg::Quaternion& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs::msg::Pose& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs::msg::PoseWithCovariance& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs::msg::PoseWithCovarianceStamped& m, const std::string& at, Leaves& out);
void flatten(const uwb_msgs::msg::Range& m, const std::string& at, Leaves& out);
void flatten(const uwb_msgs::msg::RangeArray& m, const std::string& at, Leaves& out);
void flatten(const uwb_msgs::msg::CalibrationCommand& m, const std::string& at, Leaves& out);
void flatten(const uwb_msgs::msg::CalibrationStatus& m, const std::string& at, Leaves& out);
void flatten(const uwb_msgs::msg::Anchor& m, const std::string& at, Leaves& out);
void flatten(const uwb_msgs::msg::AnchorMap& m, const std::string& at, Leaves& out);
void flatten(const uwb_msgs::msg::TagFix& m, const std::string& at, Leaves& out);
// /tf and the RViz markers.
void flatten(const builtin_interfaces::msg::Duration& m, const std::string& at, Leaves& out);
void flatten(const std_msgs::msg::ColorRGBA& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs::msg::Vector3& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs::msg::Transform& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs::msg::TransformStamped& m, const std::string& at, Leaves& out);
void flatten(const tf2_msgs::msg::TFMessage& m, const std::string& at, Leaves& out);
void flatten(const sensor_msgs::msg::CompressedImage& m, const std::string& at, Leaves& out);
void flatten(const visualization_msgs::msg::UVCoordinate& m, const std::string& at, Leaves& out);
void flatten(const visualization_msgs::msg::MeshFile& m, const std::string& at, Leaves& out);
void flatten(const visualization_msgs::msg::Marker& m, const std::string& at, Leaves& out);
void flatten(const visualization_msgs::msg::MarkerArray& m, const std::string& at, Leaves& out);

}  // namespace uwb::interop
