#include "flatten_cyclone.hpp"

#include "leaf_path.hpp"

namespace uwb::interop {
namespace {

template <typename T, std::size_t N>
void flatten_array(const T (&a)[N], const std::string& at, Leaves& out) {
  for (std::size_t i = 0; i < N; ++i) out.add(element(at, i), a[i]);
}

// A Cyclone sequence: {_maximum, _length, _buffer, _release}.
template <typename Sequence>
void flatten_sequence(const Sequence& s, const std::string& at, Leaves& out) {
  out.add_length(at, s._length);
  for (uint32_t i = 0; i < s._length; ++i) flatten(s._buffer[i], element(at, i), out);
}

std::string text(const char* s) { return s == nullptr ? std::string() : std::string(s); }

// A Cyclone sequence of octets (sequence<uint8>).
template <typename Sequence>
void flatten_bytes(const Sequence& s, const std::string& at, Leaves& out) {
  out.add_length(at, s._length);
  for (uint32_t i = 0; i < s._length; ++i) out.add(element(at, i), static_cast<uint8_t>(s._buffer[i]));
}

}  // namespace

void flatten(const builtin_interfaces_msg_dds__Time_& m, const std::string& at, Leaves& out) {
  out.add(field(at, "sec"), m.sec);
  out.add(field(at, "nanosec"), m.nanosec);
}

void flatten(const std_msgs_msg_dds__Header_& m, const std::string& at, Leaves& out) {
  flatten(m.stamp, field(at, "stamp"), out);
  out.add(field(at, "frame_id"), text(m.frame_id));
}

void flatten(const geometry_msgs_msg_dds__Point_& m, const std::string& at, Leaves& out) {
  out.add(field(at, "x"), m.x);
  out.add(field(at, "y"), m.y);
  out.add(field(at, "z"), m.z);
}

void flatten(const geometry_msgs_msg_dds__Quaternion_& m, const std::string& at, Leaves& out) {
  out.add(field(at, "x"), m.x);
  out.add(field(at, "y"), m.y);
  out.add(field(at, "z"), m.z);
  out.add(field(at, "w"), m.w, 1.0);
}

void flatten(const geometry_msgs_msg_dds__Pose_& m, const std::string& at, Leaves& out) {
  flatten(m.position, field(at, "position"), out);
  flatten(m.orientation, field(at, "orientation"), out);
}

void flatten(const geometry_msgs_msg_dds__PoseWithCovariance_& m, const std::string& at, Leaves& out) {
  flatten(m.pose, field(at, "pose"), out);
  flatten_array(m.covariance, field(at, "covariance"), out);
}

void flatten(const geometry_msgs_msg_dds__PoseWithCovarianceStamped_& m, const std::string& at, Leaves& out) {
  flatten(m.header, field(at, "header"), out);
  flatten(m.pose, field(at, "pose"), out);
}

void flatten(const uwb_msgs_msg_dds__Range_& m, const std::string& at, Leaves& out) {
  flatten(m.stamp, field(at, "stamp"), out);
  out.add(field(at, "initiator"), m.initiator);
  out.add(field(at, "responder"), m.responder);
  out.add(field(at, "kind"), m.kind);
  out.add(field(at, "distance"), m.distance);
  out.add(field(at, "stddev"), m.stddev);
  out.add(field(at, "samples"), m.samples);
  out.add(field(at, "quality"), m.quality);
}

void flatten(const uwb_msgs_msg_dds__RangeArray_& m, const std::string& at, Leaves& out) {
  flatten(m.header, field(at, "header"), out);
  out.add(field(at, "round"), m.round);
  flatten_sequence(m.ranges, field(at, "ranges"), out);
}

void flatten(const uwb_msgs_msg_dds__CalibrationCommand_& m, const std::string& at, Leaves& out) {
  flatten(m.header, field(at, "header"), out);
  out.add(field(at, "command"), m.command);
  out.add(field(at, "request_id"), m.request_id);
  out.add(field(at, "measurements_per_pair"), m.measurements_per_pair);
}

void flatten(const uwb_msgs_msg_dds__CalibrationStatus_& m, const std::string& at, Leaves& out) {
  flatten(m.header, field(at, "header"), out);
  out.add(field(at, "request_id"), m.request_id);
  out.add(field(at, "state"), m.state);
  out.add(field(at, "progress"), m.progress);
  out.add(field(at, "message"), text(m.message));
}

void flatten(const uwb_msgs_msg_dds__Anchor_& m, const std::string& at, Leaves& out) {
  out.add(field(at, "id"), m.id);
  flatten(m.position, field(at, "position"), out);
  flatten_array(m.covariance, field(at, "covariance"), out);
  out.add(field(at, "is_fixed"), m.is_fixed);
  out.add(field(at, "range_offset"), m.range_offset);
  out.add(field(at, "range_offset_variance"), m.range_offset_variance);
}

void flatten(const uwb_msgs_msg_dds__AnchorMap_& m, const std::string& at, Leaves& out) {
  flatten(m.header, field(at, "header"), out);
  out.add(field(at, "calibration_id"), m.calibration_id);
  out.add(field(at, "request_id"), m.request_id);
  out.add(field(at, "residual_rms"), m.residual_rms);
  flatten_sequence(m.anchors, field(at, "anchors"), out);
}

void flatten(const uwb_msgs_msg_dds__TagFix_& m, const std::string& at, Leaves& out) {
  flatten(m.header, field(at, "header"), out);
  out.add(field(at, "tag"), m.tag);
  flatten(m.position, field(at, "position"), out);
  flatten_array(m.covariance, field(at, "covariance"), out);
  out.add(field(at, "calibration_id"), m.calibration_id);
  out.add(field(at, "anchors_used"), m.anchors_used);
  out.add(field(at, "residual_rms"), m.residual_rms);
}

void flatten(const builtin_interfaces_msg_dds__Duration_& m, const std::string& at, Leaves& out) {
  out.add(field(at, "sec"), m.sec);
  out.add(field(at, "nanosec"), m.nanosec);
}

void flatten(const std_msgs_msg_dds__ColorRGBA_& m, const std::string& at, Leaves& out) {
  out.add(field(at, "r"), m.r);
  out.add(field(at, "g"), m.g);
  out.add(field(at, "b"), m.b);
  out.add(field(at, "a"), m.a);
}

void flatten(const geometry_msgs_msg_dds__Vector3_& m, const std::string& at, Leaves& out) {
  out.add(field(at, "x"), m.x);
  out.add(field(at, "y"), m.y);
  out.add(field(at, "z"), m.z);
}

void flatten(const geometry_msgs_msg_dds__Transform_& m, const std::string& at, Leaves& out) {
  flatten(m.translation, field(at, "translation"), out);
  flatten(m.rotation, field(at, "rotation"), out);
}

void flatten(const geometry_msgs_msg_dds__TransformStamped_& m, const std::string& at, Leaves& out) {
  flatten(m.header, field(at, "header"), out);
  out.add(field(at, "child_frame_id"), text(m.child_frame_id));
  flatten(m.transform, field(at, "transform"), out);
}

void flatten(const tf2_msgs_msg_dds__TFMessage_& m, const std::string& at, Leaves& out) {
  flatten_sequence(m.transforms, field(at, "transforms"), out);
}

void flatten(const sensor_msgs_msg_dds__CompressedImage_& m, const std::string& at, Leaves& out) {
  flatten(m.header, field(at, "header"), out);
  out.add(field(at, "format"), text(m.format));
  flatten_bytes(m.data, field(at, "data"), out);
}

void flatten(const visualization_msgs_msg_dds__UVCoordinate_& m, const std::string& at, Leaves& out) {
  out.add(field(at, "u"), m.u);
  out.add(field(at, "v"), m.v);
}

void flatten(const visualization_msgs_msg_dds__MeshFile_& m, const std::string& at, Leaves& out) {
  out.add(field(at, "filename"), text(m.filename));
  flatten_bytes(m.data, field(at, "data"), out);
}

void flatten(const visualization_msgs_msg_dds__Marker_& m, const std::string& at, Leaves& out) {
  flatten(m.header, field(at, "header"), out);
  out.add(field(at, "ns"), text(m.ns));
  out.add(field(at, "id"), m.id);
  out.add(field(at, "type"), m.type);
  out.add(field(at, "action"), m.action);
  flatten(m.pose, field(at, "pose"), out);
  flatten(m.scale, field(at, "scale"), out);
  flatten(m.color, field(at, "color"), out);
  flatten(m.lifetime, field(at, "lifetime"), out);
  out.add(field(at, "frame_locked"), m.frame_locked);
  flatten_sequence(m.points, field(at, "points"), out);
  flatten_sequence(m.colors, field(at, "colors"), out);
  out.add(field(at, "texture_resource"), text(m.texture_resource));
  flatten(m.texture, field(at, "texture"), out);
  flatten_sequence(m.uv_coordinates, field(at, "uv_coordinates"), out);
  out.add(field(at, "text"), text(m.text));
  out.add(field(at, "mesh_resource"), text(m.mesh_resource));
  flatten(m.mesh_file, field(at, "mesh_file"), out);
  out.add(field(at, "mesh_use_embedded_materials"), m.mesh_use_embedded_materials);
}

void flatten(const visualization_msgs_msg_dds__MarkerArray_& m, const std::string& at, Leaves& out) {
  flatten_sequence(m.markers, field(at, "markers"), out);
}

}  // namespace uwb::interop
