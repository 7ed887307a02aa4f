// One case per message type the interop test exchanges: the fastddsgen type, the Cyclone C type,
// ROS 2's wire type name, and the topic and QoS profile our participants use for it.
// uwb_msgs/Range and uwb_msgs/Anchor have no topic of their own in the contract (they travel
// inside RangeArray and AnchorMap); they get test topics with a volatile and a transient-local
// profile, so a ROS 2 node that publishes them alone is covered too.
#pragma once

#include <string>
#include <type_traits>

#include <geometry_msgs/msg/PoseWithCovarianceStampedPubSubTypes.h>
#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/AnchorPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/RangePubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>
#include <tf2_msgs/msg/TFMessagePubSubTypes.h>
#include <visualization_msgs/msg/MarkerArrayPubSubTypes.h>

#include "cyclone_types.hpp"
#include "uwb/dds/topics.hpp"

namespace uwb::interop {

#define UWB_INTEROP_CASE(NAME, PUBSUB, CTYPE, WIRE_TYPE, ROS_TOPIC, PROFILE, LATCHED)          \
  struct NAME {                                                                                \
    using PubSubType = PUBSUB;                                                                 \
    using Message = PUBSUB::type;                                                              \
    using Cyclone = CTYPE;                                                                     \
    static constexpr const char* kWireType = WIRE_TYPE;                                        \
    static const dds_topic_descriptor_t& descriptor() { return CTYPE##_desc; }                 \
    static std::string ros_topic() { return ROS_TOPIC; }                                       \
    static std::string profile() { return PROFILE; }                                           \
    /* Transient local in the contract: a ROS 2 writer must be transient local to match. */    \
    static constexpr bool kTransientLocal = LATCHED;                                           \
  }

UWB_INTEROP_CASE(Range, uwb_msgs::msg::RangePubSubType, uwb_msgs_msg_dds__Range_,
                 "uwb_msgs::msg::dds_::Range_", "/uwb/interop/range", dds::kRanges.profile, false);
UWB_INTEROP_CASE(RangeArray, uwb_msgs::msg::RangeArrayPubSubType, uwb_msgs_msg_dds__RangeArray_,
                 "uwb_msgs::msg::dds_::RangeArray_", dds::kRanges.ros_name, dds::kRanges.profile, false);
UWB_INTEROP_CASE(CalibrationCommand, uwb_msgs::msg::CalibrationCommandPubSubType,
                 uwb_msgs_msg_dds__CalibrationCommand_, "uwb_msgs::msg::dds_::CalibrationCommand_",
                 dds::kCalibrationCommand.ros_name, dds::kCalibrationCommand.profile, false);
UWB_INTEROP_CASE(CalibrationStatus, uwb_msgs::msg::CalibrationStatusPubSubType,
                 uwb_msgs_msg_dds__CalibrationStatus_, "uwb_msgs::msg::dds_::CalibrationStatus_",
                 dds::kCalibrationStatus.ros_name, dds::kCalibrationStatus.profile, true);
UWB_INTEROP_CASE(Anchor, uwb_msgs::msg::AnchorPubSubType, uwb_msgs_msg_dds__Anchor_,
                 "uwb_msgs::msg::dds_::Anchor_", "/uwb/interop/anchor", dds::kAnchors.profile, true);
UWB_INTEROP_CASE(AnchorMap, uwb_msgs::msg::AnchorMapPubSubType, uwb_msgs_msg_dds__AnchorMap_,
                 "uwb_msgs::msg::dds_::AnchorMap_", dds::kAnchors.ros_name, dds::kAnchors.profile, true);
UWB_INTEROP_CASE(TagFix, uwb_msgs::msg::TagFixPubSubType, uwb_msgs_msg_dds__TagFix_,
                 "uwb_msgs::msg::dds_::TagFix_", dds::kTags.ros_name, dds::kTags.profile, false);
UWB_INTEROP_CASE(TagPose, geometry_msgs::msg::PoseWithCovarianceStampedPubSubType,
                 geometry_msgs_msg_dds__PoseWithCovarianceStamped_,
                 "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_", dds::tag_pose_topic(0x00a3),
                 dds::kTagPoseProfile, false);
// ROS 2's own /tf and RViz types, with the profiles of the topics we publish them on.
UWB_INTEROP_CASE(Tf, tf2_msgs::msg::TFMessagePubSubType, tf2_msgs_msg_dds__TFMessage_,
                 "tf2_msgs::msg::dds_::TFMessage_", dds::kTf.ros_name, dds::kTf.profile, false);
UWB_INTEROP_CASE(AnchorMarkers, visualization_msgs::msg::MarkerArrayPubSubType,
                 visualization_msgs_msg_dds__MarkerArray_, "visualization_msgs::msg::dds_::MarkerArray_",
                 dds::kAnchorMarkers.ros_name, dds::kAnchorMarkers.profile, true);

#undef UWB_INTEROP_CASE

// The position of T in Ts...: each case's DDS domain ids derive from it, so they never collide.
template <typename T, typename... Ts>
struct IndexOf;
template <typename T, typename... Ts>
struct IndexOf<T, T, Ts...> : std::integral_constant<int, 0> {};
template <typename T, typename U, typename... Ts>
struct IndexOf<T, U, Ts...> : std::integral_constant<int, 1 + IndexOf<T, Ts...>::value> {};

}  // namespace uwb::interop
