// Copies a fastddsgen C++ message into the Cyclone C type of the same IDL, so the Cyclone writer
// sends what a ROS 2 node would. Strings and sequence buffers are allocated with Cyclone's
// allocator; CycloneSample frees them.
#pragma once

#include "cyclone_sample.hpp"
#include "cyclone_types.hpp"
#include "flatten_fast.hpp"

namespace uwb::interop {

void to_cyclone(const geometry_msgs::msg::PoseWithCovarianceStamped& in,
                geometry_msgs_msg_dds__PoseWithCovarianceStamped_& out);
void to_cyclone(const uwb_msgs::msg::Range& in, uwb_msgs_msg_dds__Range_& out);
void to_cyclone(const uwb_msgs::msg::RangeArray& in, uwb_msgs_msg_dds__RangeArray_& out);
void to_cyclone(const uwb_msgs::msg::CalibrationCommand& in, uwb_msgs_msg_dds__CalibrationCommand_& out);
void to_cyclone(const uwb_msgs::msg::CalibrationStatus& in, uwb_msgs_msg_dds__CalibrationStatus_& out);
void to_cyclone(const uwb_msgs::msg::Anchor& in, uwb_msgs_msg_dds__Anchor_& out);
void to_cyclone(const uwb_msgs::msg::AnchorMap& in, uwb_msgs_msg_dds__AnchorMap_& out);
void to_cyclone(const uwb_msgs::msg::TagFix& in, uwb_msgs_msg_dds__TagFix_& out);
// /tf and the RViz markers, and the elements of their sequences.
void to_cyclone(const tf2_msgs::msg::TFMessage& in, tf2_msgs_msg_dds__TFMessage_& out);
void to_cyclone(const visualization_msgs::msg::MarkerArray& in, visualization_msgs_msg_dds__MarkerArray_& out);
void to_cyclone(const geometry_msgs::msg::TransformStamped& in, geometry_msgs_msg_dds__TransformStamped_& out);
void to_cyclone(const visualization_msgs::msg::Marker& in, visualization_msgs_msg_dds__Marker_& out);
void to_cyclone(const geometry_msgs::msg::Point& in, geometry_msgs_msg_dds__Point_& out);
void to_cyclone(const std_msgs::msg::ColorRGBA& in, std_msgs_msg_dds__ColorRGBA_& out);
void to_cyclone(const visualization_msgs::msg::UVCoordinate& in, visualization_msgs_msg_dds__UVCoordinate_& out);

}  // namespace uwb::interop
