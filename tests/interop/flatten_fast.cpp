#include "flatten_fast.hpp"

#include "leaf_path.hpp"

namespace uwb::interop {
namespace {

template <typename Array>
void flatten_array(const Array& a, const std::string& at, Leaves& out) {
  for (std::size_t i = 0; i < a.size(); ++i) out.add(element(at, i), a[i]);
}

template <typename Element>
void flatten_sequence(const std::vector<Element>& s, const std::string& at, Leaves& out) {
  out.add_length(at, s.size());
  for (std::size_t i = 0; i < s.size(); ++i) flatten(s[i], element(at, i), out);
}

}  // namespace

void flatten(const builtin_interfaces::msg::Time& m, const std::string& at, Leaves& out) {
  out.add(field(at, "sec"), m.sec());
  out.add(field(at, "nanosec"), m.nanosec());
}

void flatten(const std_msgs::msg::Header& m, const std::string& at, Leaves& out) {
  flatten(m.stamp(), field(at, "stamp"), out);
  out.add(field(at, "frame_id"), m.frame_id());
}

void flatten(const geometry_msgs::msg::Point& m, const std::string& at, Leaves& out) {
  out.add(field(at, "x"), m.x());
  out.add(field(at, "y"), m.y());
  out.add(field(at, "z"), m.z());
}

void flatten(const geometry_msgs::msg::Quaternion& m, const std::string& at, Leaves& out) {
  out.add(field(at, "x"), m.x());
  out.add(field(at, "y"), m.y());
  out.add(field(at, "z"), m.z());
  out.add(field(at, "w"), m.w(), 1.0);
}

void flatten(const geometry_msgs::msg::Pose& m, const std::string& at, Leaves& out) {
  flatten(m.position(), field(at, "position"), out);
  flatten(m.orientation(), field(at, "orientation"), out);
}

void flatten(const geometry_msgs::msg::PoseWithCovariance& m, const std::string& at, Leaves& out) {
  flatten(m.pose(), field(at, "pose"), out);
  flatten_array(m.covariance(), field(at, "covariance"), out);
}

void flatten(const geometry_msgs::msg::PoseWithCovarianceStamped& m, const std::string& at, Leaves& out) {
  flatten(m.header(), field(at, "header"), out);
  flatten(m.pose(), field(at, "pose"), out);
}

void flatten(const uwb_msgs::msg::Range& m, const std::string& at, Leaves& out) {
  flatten(m.stamp(), field(at, "stamp"), out);
  out.add(field(at, "initiator"), m.initiator());
  out.add(field(at, "responder"), m.responder());
  out.add(field(at, "kind"), m.kind());
  out.add(field(at, "distance"), m.distance());
  out.add(field(at, "stddev"), m.stddev());
  out.add(field(at, "samples"), m.samples());
  out.add(field(at, "quality"), m.quality());
}

void flatten(const uwb_msgs::msg::RangeArray& m, const std::string& at, Leaves& out) {
  flatten(m.header(), field(at, "header"), out);
  out.add(field(at, "round"), m.round());
  flatten_sequence(m.ranges(), field(at, "ranges"), out);
}

void flatten(const uwb_msgs::msg::CalibrationCommand& m, const std::string& at, Leaves& out) {
  flatten(m.header(), field(at, "header"), out);
  out.add(field(at, "command"), m.command());
  out.add(field(at, "request_id"), m.request_id());
  out.add(field(at, "measurements_per_pair"), m.measurements_per_pair());
}

void flatten(const uwb_msgs::msg::CalibrationStatus& m, const std::string& at, Leaves& out) {
  flatten(m.header(), field(at, "header"), out);
  out.add(field(at, "request_id"), m.request_id());
  out.add(field(at, "state"), m.state());
  out.add(field(at, "progress"), m.progress());
  out.add(field(at, "message"), m.message());
}

void flatten(const uwb_msgs::msg::Anchor& m, const std::string& at, Leaves& out) {
  out.add(field(at, "id"), m.id());
  flatten(m.position(), field(at, "position"), out);
  flatten_array(m.covariance(), field(at, "covariance"), out);
  out.add(field(at, "is_fixed"), m.is_fixed());
  out.add(field(at, "range_offset"), m.range_offset());
  out.add(field(at, "range_offset_variance"), m.range_offset_variance());
}

void flatten(const uwb_msgs::msg::AnchorMap& m, const std::string& at, Leaves& out) {
  flatten(m.header(), field(at, "header"), out);
  out.add(field(at, "calibration_id"), m.calibration_id());
  out.add(field(at, "request_id"), m.request_id());
  out.add(field(at, "residual_rms"), m.residual_rms());
  flatten_sequence(m.anchors(), field(at, "anchors"), out);
}

void flatten(const uwb_msgs::msg::TagFix& m, const std::string& at, Leaves& out) {
  flatten(m.header(), field(at, "header"), out);
  out.add(field(at, "tag"), m.tag());
  flatten(m.position(), field(at, "position"), out);
  flatten_array(m.covariance(), field(at, "covariance"), out);
  out.add(field(at, "calibration_id"), m.calibration_id());
  out.add(field(at, "anchors_used"), m.anchors_used());
  out.add(field(at, "residual_rms"), m.residual_rms());
}

}  // namespace uwb::interop
