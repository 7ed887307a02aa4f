// Frame names and the TFMessages of maps and fixes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "uwb/viz/frames.hpp"
#include "uwb/viz/transforms.hpp"

namespace uwb::viz {
namespace {

builtin_interfaces::msg::Time stamp(int32_t sec, uint32_t nanosec) {
  builtin_interfaces::msg::Time t;
  t.sec(sec);
  t.nanosec(nanosec);
  return t;
}

TEST(VizFrames, AnchorsInDecimalTagsInFourHexDigits) {
  EXPECT_EQ(anchor_frame("site1", 3), "site1/anchor_3");
  EXPECT_EQ(anchor_frame("site1", 65535), "site1/anchor_65535");
  EXPECT_EQ(tag_frame("site1", 0x1A01), "site1/tag_1a01");
  EXPECT_EQ(tag_frame("net0", 0x00a3), "net0/tag_00a3");
}

void expect_translation(const geometry_msgs::msg::TransformStamped& t, const std::string& parent,
                        const std::string& child, const Eigen::Vector3d& p, const builtin_interfaces::msg::Time& s) {
  EXPECT_EQ(t.header().frame_id(), parent);
  EXPECT_EQ(t.child_frame_id(), child);
  EXPECT_EQ(t.header().stamp().sec(), s.sec());
  EXPECT_EQ(t.header().stamp().nanosec(), s.nanosec());
  EXPECT_DOUBLE_EQ(t.transform().translation().x(), p.x());
  EXPECT_DOUBLE_EQ(t.transform().translation().y(), p.y());
  EXPECT_DOUBLE_EQ(t.transform().translation().z(), p.z());
  EXPECT_DOUBLE_EQ(t.transform().rotation().x(), 0.0);
  EXPECT_DOUBLE_EQ(t.transform().rotation().y(), 0.0);
  EXPECT_DOUBLE_EQ(t.transform().rotation().z(), 0.0);
  EXPECT_DOUBLE_EQ(t.transform().rotation().w(), 1.0);
}

TEST(VizTransforms, OneFramePerAnchorBelowTheNetworkInMapOrder) {
  std::vector<MapAnchor> anchors(3);
  anchors[0].id = 7;
  anchors[1].id = 2;
  anchors[1].position = {8.0, 0.0, 0.5};
  anchors[2].id = 40;
  anchors[2].position = {6.0, -7.0, 1.25};
  const auto s = stamp(1700000000, 123456789);
  const tf2_msgs::msg::TFMessage m = anchor_transforms(anchors, "site1", s);
  ASSERT_EQ(m.transforms().size(), 3u);
  expect_translation(m.transforms()[0], "site1", "site1/anchor_7", anchors[0].position, s);
  expect_translation(m.transforms()[1], "site1", "site1/anchor_2", anchors[1].position, s);
  expect_translation(m.transforms()[2], "site1", "site1/anchor_40", anchors[2].position, s);
}

TEST(VizTransforms, NoFrameForAPositionThatIsNotFinite) {
  std::vector<MapAnchor> anchors(2);
  anchors[0].id = 1;
  anchors[0].position.y() = std::numeric_limits<double>::quiet_NaN();
  anchors[1].id = 2;
  const tf2_msgs::msg::TFMessage m = anchor_transforms(anchors, "n", stamp(1, 2));
  ASSERT_EQ(m.transforms().size(), 1u);
  EXPECT_EQ(m.transforms()[0].child_frame_id(), "n/anchor_2");
  EXPECT_TRUE(tag_transform(5, Eigen::Vector3d(1.0, std::numeric_limits<double>::infinity(), 0.0), "n", stamp(1, 2))
                  .transforms()
                  .empty());
  EXPECT_TRUE(anchor_transforms({}, "n", stamp(1, 2)).transforms().empty());
}

TEST(VizTransforms, TagFrameAtTheFixStampedWithIt) {
  const auto s = stamp(42, 999999999);
  const tf2_msgs::msg::TFMessage m = tag_transform(0x1A01, Eigen::Vector3d(3.0, 4.0, 1.5), "site1", s);
  ASSERT_EQ(m.transforms().size(), 1u);
  expect_translation(m.transforms()[0], "site1", "site1/tag_1a01", Eigen::Vector3d(3.0, 4.0, 1.5), s);
}

}  // namespace
}  // namespace uwb::viz
