// Anchor maps and tag fixes as tf2_msgs/msg/TFMessage: one transform per anchor or tag from the
// map frame (`network`) to its own frame (frames.hpp), a pure translation (rotation identity:
// ranging measures no orientation).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <builtin_interfaces/msg/Time.h>
#include <geometry_msgs/msg/TransformStamped.h>
#include <tf2_msgs/msg/TFMessage.h>

#include "uwb/viz/map_anchor.hpp"

namespace uwb::viz {

// parent -> child, translated by `translation`, not rotated.
geometry_msgs::msg::TransformStamped translation(const std::string& parent, const std::string& child,
                                                 const builtin_interfaces::msg::Time& stamp,
                                                 const Eigen::Vector3d& translation);

// `network` -> `network`/anchor_<id> for every anchor with a finite position, in map order (tf2
// refuses transforms with NaN; an anchor without a position has no frame).
tf2_msgs::msg::TFMessage anchor_transforms(const std::vector<MapAnchor>& anchors, const std::string& network,
                                           const builtin_interfaces::msg::Time& stamp);

// `network` -> `network`/tag_<hex4> at the fix's position; no transform when it is not finite.
tf2_msgs::msg::TFMessage tag_transform(uint16_t tag, const Eigen::Vector3d& position, const std::string& network,
                                       const builtin_interfaces::msg::Time& stamp);

}  // namespace uwb::viz
