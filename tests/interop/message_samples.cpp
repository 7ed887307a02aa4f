#include "message_samples.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace uwb::interop {
namespace {

// Distinct non-zero values, one per call, starting at a seed-dependent point.
class Values {
 public:
  explicit Values(int seed) : k_(static_cast<uint32_t>(seed) * 1000u + 1u) {}
  uint8_t u8() { return static_cast<uint8_t>(1 + next() % 250); }
  uint16_t u16() { return static_cast<uint16_t>(1000 + (next() * 7) % 60000); }
  uint32_t u32() { return 100000u + next() * 13u; }
  int32_t i32() { return -1700000000 + static_cast<int32_t>(next()); }
  float f32() { return (static_cast<float>(next()) + 0.5f) * 0.37f; }
  double f64() { return (static_cast<double>(next()) + 0.25) * 1.0e-3 + 1.0 / 3.0; }
  std::string str(const std::string& base) { return base + "-" + std::to_string(next()); }

 private:
  uint32_t next() { return k_++; }
  uint32_t k_;
};

void fill(builtin_interfaces::msg::Time& m, Values& v) {
  m.sec(v.i32());
  m.nanosec(v.u32());
}

void fill(std_msgs::msg::Header& m, Values& v) {
  fill(m.stamp(), v);
  m.frame_id(v.str("net\xc3\xbc"));  // "netü-<n>": UTF-8, odd length
}

void fill(geometry_msgs::msg::Point& m, Values& v) {
  m.x(v.f64());
  m.y(-v.f64());
  m.z(v.f64());
}

void fill(geometry_msgs::msg::Quaternion& m, Values& v) {
  // A unit quaternion with four different components, none of them the default (0, 0, 0, 1).
  const double a = 1.0 + 0.01 * (v.u8() % 50);
  const double n = std::sqrt(a * a + 4.0 + 9.0 + 16.0);
  m.x(a / n);
  m.y(-2.0 / n);
  m.z(3.0 / n);
  m.w(4.0 / n);
}

void fill(geometry_msgs::msg::Pose& m, Values& v) {
  fill(m.position(), v);
  fill(m.orientation(), v);
}

template <std::size_t N>
void fill(std::array<double, N>& a, Values& v) {
  for (double& x : a) x = v.f64();
}

void fill(uwb_msgs::msg::Range& m, Values& v) {
  fill(m.stamp(), v);
  m.initiator(v.u16());
  m.responder(v.u16());
  m.kind(uwb_msgs::msg::Range_Constants::KIND_ANCHOR_TAG);
  m.distance(v.f32());
  m.stddev(v.f32());
  m.samples(v.u16());
  m.quality(static_cast<uint8_t>(1 + v.u8() % 100));
}

void fill(uwb_msgs::msg::Anchor& m, Values& v) {
  m.id(v.u16());
  fill(m.position(), v);
  fill(m.covariance(), v);
  m.is_fixed(true);
  m.range_offset(-v.f64());
  m.range_offset_variance(v.f64() * 1.0e-3);
}

void fill(geometry_msgs::msg::Vector3& m, Values& v) {
  m.x(-v.f64());
  m.y(v.f64());
  m.z(-v.f64());
}

void fill(std_msgs::msg::ColorRGBA& m, Values& v) {
  m.r(v.f32());
  m.g(v.f32());
  m.b(v.f32());
  m.a(v.f32());
}

void fill(std::vector<uint8_t>& bytes, Values& v) {
  bytes.resize(5);
  for (uint8_t& b : bytes) b = v.u8();
  bytes[1] = 0xff;  // a byte beyond ASCII
}

void fill(geometry_msgs::msg::TransformStamped& m, Values& v) {
  fill(m.header(), v);
  m.child_frame_id(v.str("net\xc3\xbc/anchor"));
  fill(m.transform().translation(), v);
  fill(m.transform().rotation(), v);
}

// Every field set, whatever the marker type would use: the layout is what is tested.
void fill(visualization_msgs::msg::Marker& m, Values& v) {
  fill(m.header(), v);
  m.ns(v.str("anchor_covariance"));
  m.id(v.i32());
  m.type(visualization_msgs::msg::Marker_Constants::TRIANGLE_LIST);
  m.action(visualization_msgs::msg::Marker_Constants::DELETE);
  fill(m.pose(), v);
  fill(m.scale(), v);
  fill(m.color(), v);
  m.lifetime().sec(v.i32());
  m.lifetime().nanosec(v.u32());
  m.frame_locked(true);
  m.points().resize(3);
  for (auto& p : m.points()) fill(p, v);
  m.colors().resize(2);
  for (auto& c : m.colors()) fill(c, v);
  m.texture_resource(v.str("embedded://tex"));
  fill(m.texture().header(), v);
  m.texture().format(v.str("png"));
  fill(m.texture().data(), v);
  m.uv_coordinates().resize(3);
  for (auto& uv : m.uv_coordinates()) {
    uv.u(v.f32());
    uv.v(v.f32());
  }
  m.text(v.str("anchor \xc3\xbc"));
  m.mesh_resource(v.str("embedded://mesh"));
  m.mesh_file().filename(v.str("mesh.stl"));
  fill(m.mesh_file().data(), v);
  m.mesh_use_embedded_materials(true);
}

}  // namespace

void fill_sample(geometry_msgs::msg::PoseWithCovarianceStamped& m, int seed) {
  Values v(seed);
  fill(m.header(), v);
  fill(m.pose().pose(), v);
  fill(m.pose().covariance(), v);
}

void fill_sample(uwb_msgs::msg::Range& m, int seed) {
  Values v(seed);
  fill(m, v);
}

void fill_sample(uwb_msgs::msg::RangeArray& m, int seed) {
  Values v(seed);
  fill(m.header(), v);
  m.round(v.u32());
  m.ranges().resize(3);
  for (auto& r : m.ranges()) fill(r, v);
}

void fill_sample(uwb_msgs::msg::CalibrationCommand& m, int seed) {
  Values v(seed);
  fill(m.header(), v);
  m.command(uwb_msgs::msg::CalibrationCommand_Constants::ABORT);
  m.request_id(v.u32());
  m.measurements_per_pair(v.u16());
}

void fill_sample(uwb_msgs::msg::CalibrationStatus& m, int seed) {
  Values v(seed);
  fill(m.header(), v);
  m.request_id(v.u32());
  m.state(uwb_msgs::msg::CalibrationStatus_Constants::FAILED);
  m.progress(0.625f);
  m.message(v.str("degenerate geometry: anchors 3 and 4 coincide"));
}

void fill_sample(uwb_msgs::msg::Anchor& m, int seed) {
  Values v(seed);
  fill(m, v);
}

void fill_sample(uwb_msgs::msg::AnchorMap& m, int seed) {
  Values v(seed);
  fill(m.header(), v);
  m.calibration_id(v.u32());
  m.request_id(v.u32());
  m.residual_rms(v.f32());
  m.anchors().resize(4);
  for (auto& a : m.anchors()) fill(a, v);
}

void fill_sample(uwb_msgs::msg::TagFix& m, int seed) {
  Values v(seed);
  fill(m.header(), v);
  m.tag(v.u16());
  fill(m.position(), v);
  fill(m.covariance(), v);
  m.calibration_id(v.u32());
  m.anchors_used(static_cast<uint8_t>(3 + v.u8() % 5));
  m.residual_rms(v.f32());
}

void fill_sample(tf2_msgs::msg::TFMessage& m, int seed) {
  Values v(seed);
  m.transforms().resize(3);
  for (auto& t : m.transforms()) fill(t, v);
}

void fill_sample(visualization_msgs::msg::MarkerArray& m, int seed) {
  Values v(seed);
  m.markers().resize(3);
  for (auto& marker : m.markers()) fill(marker, v);
}

}  // namespace uwb::interop
