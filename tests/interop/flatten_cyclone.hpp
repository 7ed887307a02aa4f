// Leaves (leaves.hpp) of the Cyclone DDS C message types, with the same paths as flatten_fast.hpp.
#pragma once

#include <string>

#include "cyclone_types.hpp"
#include "leaves.hpp"

namespace uwb::interop {

void flatten(const builtin_interfaces_msg_dds__Time_& m, const std::string& at, Leaves& out);
void flatten(const std_msgs_msg_dds__Header_& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs_msg_dds__Point_& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs_msg_dds__Quaternion_& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs_msg_dds__Pose_& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs_msg_dds__PoseWithCovariance_& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs_msg_dds__PoseWithCovarianceStamped_& m, const std::string& at, Leaves& out);
void flatten(const uwb_msgs_msg_dds__Range_& m, const std::string& at, Leaves& out);
void flatten(const uwb_msgs_msg_dds__RangeArray_& m, const std::string& at, Leaves& out);
void flatten(const uwb_msgs_msg_dds__CalibrationCommand_& m, const std::string& at, Leaves& out);
void flatten(const uwb_msgs_msg_dds__CalibrationStatus_& m, const std::string& at, Leaves& out);
void flatten(const uwb_msgs_msg_dds__Anchor_& m, const std::string& at, Leaves& out);
void flatten(const uwb_msgs_msg_dds__AnchorMap_& m, const std::string& at, Leaves& out);
void flatten(const uwb_msgs_msg_dds__TagFix_& m, const std::string& at, Leaves& out);
// /tf and the RViz markers.
void flatten(const builtin_interfaces_msg_dds__Duration_& m, const std::string& at, Leaves& out);
void flatten(const std_msgs_msg_dds__ColorRGBA_& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs_msg_dds__Vector3_& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs_msg_dds__Transform_& m, const std::string& at, Leaves& out);
void flatten(const geometry_msgs_msg_dds__TransformStamped_& m, const std::string& at, Leaves& out);
void flatten(const tf2_msgs_msg_dds__TFMessage_& m, const std::string& at, Leaves& out);
void flatten(const sensor_msgs_msg_dds__CompressedImage_& m, const std::string& at, Leaves& out);
void flatten(const visualization_msgs_msg_dds__UVCoordinate_& m, const std::string& at, Leaves& out);
void flatten(const visualization_msgs_msg_dds__MeshFile_& m, const std::string& at, Leaves& out);
void flatten(const visualization_msgs_msg_dds__Marker_& m, const std::string& at, Leaves& out);
void flatten(const visualization_msgs_msg_dds__MarkerArray_& m, const std::string& at, Leaves& out);

}  // namespace uwb::interop
