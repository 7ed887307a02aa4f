#include "to_cyclone.hpp"

#include <algorithm>
#include <array>
#include <type_traits>
#include <vector>

namespace uwb::interop {
namespace {

void copy(const builtin_interfaces::msg::Time& in, builtin_interfaces_msg_dds__Time_& out) {
  out.sec = in.sec();
  out.nanosec = in.nanosec();
}

void copy(const std_msgs::msg::Header& in, std_msgs_msg_dds__Header_& out) {
  copy(in.stamp(), out.stamp);
  out.frame_id = dds_string_dup(in.frame_id().c_str());
}

void copy(const geometry_msgs::msg::Point& in, geometry_msgs_msg_dds__Point_& out) {
  out.x = in.x();
  out.y = in.y();
  out.z = in.z();
}

void copy(const geometry_msgs::msg::Quaternion& in, geometry_msgs_msg_dds__Quaternion_& out) {
  out.x = in.x();
  out.y = in.y();
  out.z = in.z();
  out.w = in.w();
}

template <std::size_t N>
void copy(const std::array<double, N>& in, double (&out)[N]) {
  std::copy(in.begin(), in.end(), out);
}

// A Cyclone sequence {_maximum, _length, _buffer, _release} from a std::vector.
template <typename Sequence, typename Element>
void copy_sequence(const std::vector<Element>& in, Sequence& out) {
  using CElement = std::remove_pointer_t<decltype(out._buffer)>;
  const auto n = static_cast<uint32_t>(in.size());
  out._buffer = static_cast<CElement*>(dds_alloc(std::max<std::size_t>(1, n) * sizeof(CElement)));
  out._maximum = n;
  out._length = n;
  out._release = true;
  for (uint32_t i = 0; i < n; ++i) to_cyclone(in[i], out._buffer[i]);
}

// A Cyclone sequence<uint8> from a std::vector<uint8_t>.
template <typename Sequence>
void copy_bytes(const std::vector<uint8_t>& in, Sequence& out) {
  const auto n = static_cast<uint32_t>(in.size());
  out._buffer = static_cast<uint8_t*>(dds_alloc(std::max<std::size_t>(1, n)));
  out._maximum = n;
  out._length = n;
  out._release = true;
  std::copy(in.begin(), in.end(), out._buffer);
}

void copy(const geometry_msgs::msg::Vector3& in, geometry_msgs_msg_dds__Vector3_& out) {
  out.x = in.x();
  out.y = in.y();
  out.z = in.z();
}

void copy(const geometry_msgs::msg::Pose& in, geometry_msgs_msg_dds__Pose_& out) {
  copy(in.position(), out.position);
  copy(in.orientation(), out.orientation);
}

void copy(const std_msgs::msg::ColorRGBA& in, std_msgs_msg_dds__ColorRGBA_& out) {
  out.r = in.r();
  out.g = in.g();
  out.b = in.b();
  out.a = in.a();
}

}  // namespace

void to_cyclone(const geometry_msgs::msg::PoseWithCovarianceStamped& in,
                geometry_msgs_msg_dds__PoseWithCovarianceStamped_& out) {
  copy(in.header(), out.header);
  copy(in.pose().pose().position(), out.pose.pose.position);
  copy(in.pose().pose().orientation(), out.pose.pose.orientation);
  copy(in.pose().covariance(), out.pose.covariance);
}

void to_cyclone(const uwb_msgs::msg::Range& in, uwb_msgs_msg_dds__Range_& out) {
  copy(in.stamp(), out.stamp);
  out.initiator = in.initiator();
  out.responder = in.responder();
  out.kind = in.kind();
  out.distance = in.distance();
  out.stddev = in.stddev();
  out.samples = in.samples();
  out.quality = in.quality();
}

void to_cyclone(const uwb_msgs::msg::RangeArray& in, uwb_msgs_msg_dds__RangeArray_& out) {
  copy(in.header(), out.header);
  out.round = in.round();
  copy_sequence(in.ranges(), out.ranges);
}

void to_cyclone(const uwb_msgs::msg::CalibrationCommand& in, uwb_msgs_msg_dds__CalibrationCommand_& out) {
  copy(in.header(), out.header);
  out.command = in.command();
  out.request_id = in.request_id();
  out.measurements_per_pair = in.measurements_per_pair();
}

void to_cyclone(const uwb_msgs::msg::CalibrationStatus& in, uwb_msgs_msg_dds__CalibrationStatus_& out) {
  copy(in.header(), out.header);
  out.request_id = in.request_id();
  out.state = in.state();
  out.progress = in.progress();
  out.message = dds_string_dup(in.message().c_str());
}

void to_cyclone(const uwb_msgs::msg::Anchor& in, uwb_msgs_msg_dds__Anchor_& out) {
  out.id = in.id();
  copy(in.position(), out.position);
  copy(in.covariance(), out.covariance);
  out.is_fixed = in.is_fixed();
  out.range_offset = in.range_offset();
  out.range_offset_variance = in.range_offset_variance();
}

void to_cyclone(const uwb_msgs::msg::AnchorMap& in, uwb_msgs_msg_dds__AnchorMap_& out) {
  copy(in.header(), out.header);
  out.calibration_id = in.calibration_id();
  out.request_id = in.request_id();
  out.residual_rms = in.residual_rms();
  copy_sequence(in.anchors(), out.anchors);
}

void to_cyclone(const uwb_msgs::msg::TagFix& in, uwb_msgs_msg_dds__TagFix_& out) {
  copy(in.header(), out.header);
  out.tag = in.tag();
  copy(in.position(), out.position);
  copy(in.covariance(), out.covariance);
  out.calibration_id = in.calibration_id();
  out.anchors_used = in.anchors_used();
  out.residual_rms = in.residual_rms();
}

void to_cyclone(const geometry_msgs::msg::Point& in, geometry_msgs_msg_dds__Point_& out) { copy(in, out); }

void to_cyclone(const std_msgs::msg::ColorRGBA& in, std_msgs_msg_dds__ColorRGBA_& out) { copy(in, out); }

void to_cyclone(const visualization_msgs::msg::UVCoordinate& in, visualization_msgs_msg_dds__UVCoordinate_& out) {
  out.u = in.u();
  out.v = in.v();
}

void to_cyclone(const geometry_msgs::msg::TransformStamped& in, geometry_msgs_msg_dds__TransformStamped_& out) {
  copy(in.header(), out.header);
  out.child_frame_id = dds_string_dup(in.child_frame_id().c_str());
  copy(in.transform().translation(), out.transform.translation);
  copy(in.transform().rotation(), out.transform.rotation);
}

void to_cyclone(const tf2_msgs::msg::TFMessage& in, tf2_msgs_msg_dds__TFMessage_& out) {
  copy_sequence(in.transforms(), out.transforms);
}

void to_cyclone(const visualization_msgs::msg::Marker& in, visualization_msgs_msg_dds__Marker_& out) {
  copy(in.header(), out.header);
  out.ns = dds_string_dup(in.ns().c_str());
  out.id = in.id();
  out.type = in.type();
  out.action = in.action();
  copy(in.pose(), out.pose);
  copy(in.scale(), out.scale);
  copy(in.color(), out.color);
  out.lifetime.sec = in.lifetime().sec();
  out.lifetime.nanosec = in.lifetime().nanosec();
  out.frame_locked = in.frame_locked();
  copy_sequence(in.points(), out.points);
  copy_sequence(in.colors(), out.colors);
  out.texture_resource = dds_string_dup(in.texture_resource().c_str());
  copy(in.texture().header(), out.texture.header);
  out.texture.format = dds_string_dup(in.texture().format().c_str());
  copy_bytes(in.texture().data(), out.texture.data);
  copy_sequence(in.uv_coordinates(), out.uv_coordinates);
  out.text = dds_string_dup(in.text().c_str());
  out.mesh_resource = dds_string_dup(in.mesh_resource().c_str());
  out.mesh_file.filename = dds_string_dup(in.mesh_file().filename().c_str());
  copy_bytes(in.mesh_file().data(), out.mesh_file.data);
  out.mesh_use_embedded_materials = in.mesh_use_embedded_materials();
}

void to_cyclone(const visualization_msgs::msg::MarkerArray& in, visualization_msgs_msg_dds__MarkerArray_& out) {
  copy_sequence(in.markers(), out.markers);
}

}  // namespace uwb::interop
