// The C type support idlc generates from the Cyclone variant of our IDL (to_cyclone_idl.cmake):
// struct uwb_msgs_msg_dds__AnchorMap_ with descriptor uwb_msgs_msg_dds__AnchorMap__desc, whose type
// name on the wire is "uwb_msgs::msg::dds_::AnchorMap_", as rmw_cyclonedds_cpp registers it.
#pragma once

#include <cyclone/builtin_interfaces/msg/Duration.h>
#include <cyclone/builtin_interfaces/msg/Time.h>
#include <cyclone/diagnostic_msgs/msg/DiagnosticArray.h>
#include <cyclone/diagnostic_msgs/msg/DiagnosticStatus.h>
#include <cyclone/diagnostic_msgs/msg/KeyValue.h>
#include <cyclone/geometry_msgs/msg/Point.h>
#include <cyclone/geometry_msgs/msg/Pose.h>
#include <cyclone/geometry_msgs/msg/PoseWithCovariance.h>
#include <cyclone/geometry_msgs/msg/PoseWithCovarianceStamped.h>
#include <cyclone/geometry_msgs/msg/Quaternion.h>
#include <cyclone/geometry_msgs/msg/Transform.h>
#include <cyclone/geometry_msgs/msg/TransformStamped.h>
#include <cyclone/geometry_msgs/msg/Vector3.h>
#include <cyclone/sensor_msgs/msg/CompressedImage.h>
#include <cyclone/std_msgs/msg/ColorRGBA.h>
#include <cyclone/std_msgs/msg/Header.h>
#include <cyclone/tf2_msgs/msg/TFMessage.h>
#include <cyclone/uwb_msgs/msg/Anchor.h>
#include <cyclone/uwb_msgs/msg/AnchorMap.h>
#include <cyclone/uwb_msgs/msg/CalibrationCommand.h>
#include <cyclone/uwb_msgs/msg/CalibrationStatus.h>
#include <cyclone/uwb_msgs/msg/Range.h>
#include <cyclone/uwb_msgs/msg/RangeArray.h>
#include <cyclone/uwb_msgs/msg/TagFix.h>
#include <cyclone/visualization_msgs/msg/Marker.h>
#include <cyclone/visualization_msgs/msg/MarkerArray.h>
#include <cyclone/visualization_msgs/msg/MeshFile.h>
#include <cyclone/visualization_msgs/msg/UVCoordinate.h>
