// An anchor map as RViz markers: spheres, id labels, 2-sigma ellipsoids, fixed anchors apart, and
// DELETEs for anchors that left the map.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "uwb/viz/anchor_markers.hpp"
#include "uwb/viz/covariance_ellipsoid.hpp"

namespace uwb::viz {
namespace {

namespace mk = visualization_msgs::msg::Marker_Constants;
using visualization_msgs::msg::Marker;

builtin_interfaces::msg::Time stamp() {
  builtin_interfaces::msg::Time t;
  t.sec(1700000123);
  t.nanosec(456);
  return t;
}

std::vector<MapAnchor> three_anchors() {
  std::vector<MapAnchor> a(3);
  a[0].id = 1;
  a[1].id = 2;
  a[1].position = {8.0, 0.0, 0.0};
  a[1].covariance(0, 0) = 0.0025;
  a[2].id = 4;
  a[2].position = {4.0, 3.0, 0.3};
  a[2].covariance = Eigen::Vector3d(0.01, 0.04, 0.0).asDiagonal();
  a[2].fixed = true;
  return a;
}

void expect_common(const Marker& m, const std::string& ns, int32_t id, int32_t action) {
  EXPECT_EQ(m.ns(), ns);
  EXPECT_EQ(m.id(), id);
  EXPECT_EQ(m.action(), action);
  EXPECT_EQ(m.header().frame_id(), "site1");
  EXPECT_EQ(m.header().stamp().sec(), stamp().sec());
  EXPECT_EQ(m.header().stamp().nanosec(), stamp().nanosec());
  EXPECT_TRUE(m.frame_locked());
  EXPECT_EQ(m.lifetime().sec(), 0);
  EXPECT_EQ(m.lifetime().nanosec(), 0u);
  EXPECT_TRUE(m.points().empty());
  EXPECT_TRUE(m.colors().empty());
}

void expect_color(const std_msgs::msg::ColorRGBA& c, const Rgba& want, float alpha) {
  EXPECT_FLOAT_EQ(c.r(), want.r);
  EXPECT_FLOAT_EQ(c.g(), want.g);
  EXPECT_FLOAT_EQ(c.b(), want.b);
  EXPECT_FLOAT_EQ(c.a(), alpha);
}

void expect_at(const Marker& m, const Eigen::Vector3d& p) {
  EXPECT_DOUBLE_EQ(m.pose().position().x(), p.x());
  EXPECT_DOUBLE_EQ(m.pose().position().y(), p.y());
  EXPECT_DOUBLE_EQ(m.pose().position().z(), p.z());
}

TEST(AnchorMarkers, SphereLabelAndEllipsoidPerAnchorFixedOnesInAnotherColour) {
  const std::vector<MapAnchor> anchors = three_anchors();
  const auto array = anchor_markers(anchors, {}, "site1", stamp());
  ASSERT_EQ(array.markers().size(), 9u);
  for (size_t i = 0; i < anchors.size(); ++i) {
    SCOPED_TRACE("anchor " + std::to_string(anchors[i].id));
    const MapAnchor& a = anchors[i];
    const Rgba& color = a.fixed ? kFixedColor : kFreeColor;
    const Marker& sphere = array.markers()[3 * i];
    expect_common(sphere, kAnchorNamespace, a.id, mk::ADD);
    EXPECT_EQ(sphere.type(), mk::SPHERE);
    expect_at(sphere, a.position);
    EXPECT_DOUBLE_EQ(sphere.pose().orientation().w(), 1.0);
    EXPECT_DOUBLE_EQ(sphere.scale().x(), kAnchorDiameterM);
    EXPECT_DOUBLE_EQ(sphere.scale().z(), kAnchorDiameterM);
    expect_color(sphere.color(), color, 1.0f);

    const Marker& label = array.markers()[3 * i + 1];
    expect_common(label, kLabelNamespace, a.id, mk::ADD);
    EXPECT_EQ(label.type(), mk::TEXT_VIEW_FACING);
    EXPECT_EQ(label.text(), std::to_string(a.id));
    expect_at(label, a.position + Eigen::Vector3d(0, 0, kLabelLiftM));
    EXPECT_DOUBLE_EQ(label.scale().z(), kLabelHeightM);
    expect_color(label.color(), kLabelColor, 1.0f);

    const Marker& ellipsoid = array.markers()[3 * i + 2];
    expect_common(ellipsoid, kCovarianceNamespace, a.id, mk::ADD);
    EXPECT_EQ(ellipsoid.type(), mk::SPHERE);
    expect_at(ellipsoid, a.position);
    const auto e = covariance_ellipsoid(a.covariance, kEllipsoidSigmas);
    ASSERT_TRUE(e.has_value());
    EXPECT_DOUBLE_EQ(ellipsoid.scale().x(), e->diameters.x());
    EXPECT_DOUBLE_EQ(ellipsoid.scale().y(), e->diameters.y());
    EXPECT_DOUBLE_EQ(ellipsoid.scale().z(), e->diameters.z());
    EXPECT_DOUBLE_EQ(ellipsoid.pose().orientation().x(), e->orientation.x());
    EXPECT_DOUBLE_EQ(ellipsoid.pose().orientation().w(), e->orientation.w());
    expect_color(ellipsoid.color(), color, kCovarianceAlpha);
  }
  // Anchor 4: sigma 0.1 and 0.2 m in the plane, none in z.
  EXPECT_NEAR(array.markers()[8].scale().z(), 4 * 0.2, 1e-12);
  EXPECT_NEAR(array.markers()[8].scale().y(), 4 * 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(array.markers()[8].scale().x(), kMinEllipsoidDiameterM);
}

TEST(AnchorMarkers, AnchorsThatLeftTheMapAreDeletedInEveryNamespace) {
  const std::vector<MapAnchor> anchors = three_anchors();
  const auto array = anchor_markers(anchors, {1, 9, 2, 4, 11}, "site1", stamp());
  ASSERT_EQ(array.markers().size(), 9u + 6u);
  const char* const namespaces[] = {kAnchorNamespace, kLabelNamespace, kCovarianceNamespace};
  for (int k = 0; k < 6; ++k) {
    const Marker& m = array.markers()[9 + static_cast<size_t>(k)];
    expect_common(m, namespaces[k % 3], k < 3 ? 9 : 11, mk::DELETE);
  }
  EXPECT_EQ(shown_ids(anchors), (std::vector<uint16_t>{1, 2, 4}));
  // Nothing left: every previous anchor deleted, nothing added.
  const auto emptied = anchor_markers({}, {1, 2, 4}, "site1", stamp());
  ASSERT_EQ(emptied.markers().size(), 9u);
  for (const Marker& m : emptied.markers()) EXPECT_EQ(m.action(), mk::DELETE);
}

TEST(AnchorMarkers, NonFinitePositionHidesTheAnchorNonFiniteCovarianceItsEllipsoid) {
  std::vector<MapAnchor> anchors = three_anchors();
  anchors[0].position.x() = std::numeric_limits<double>::quiet_NaN();
  anchors[1].covariance(1, 1) = std::numeric_limits<double>::infinity();
  const auto array = anchor_markers(anchors, {1, 2, 4}, "site1", stamp());
  // Anchor 2: sphere, label, DELETE of its ellipsoid; anchor 4: three; anchor 1: three DELETEs.
  ASSERT_EQ(array.markers().size(), 9u);
  EXPECT_EQ(array.markers()[0].id(), 2);
  expect_common(array.markers()[2], kCovarianceNamespace, 2, mk::DELETE);
  EXPECT_EQ(array.markers()[3].id(), 4);
  for (size_t k = 6; k < 9; ++k) expect_common(array.markers()[k], array.markers()[k].ns(), 1, mk::DELETE);
  EXPECT_EQ(shown_ids(anchors), (std::vector<uint16_t>{2, 4}));
}

}  // namespace
}  // namespace uwb::viz
