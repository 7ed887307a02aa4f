// Messages through bags as ROS 2 stores them: the PubSubTypes' CDR with its encapsulation header.
// Our messages come back equal; the real bag's sensor_msgs/Range and geometry_msgs/PoseStamped
// decode to the values rosbag2 recorded (read independently with Python's struct from the file);
// a message cut short never decodes.
#include <cmath>

#include <gtest/gtest.h>

#include <geometry_msgs/msg/PoseStampedPubSubTypes.h>
#include <sensor_msgs/msg/RangePubSubTypes.h>
#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

#include "process.hpp"
#include "uwb/bag/bag_reader.hpp"
#include "uwb/bag/bag_writer.hpp"
#include "uwb/dds/cdr.hpp"

namespace {
namespace msg = uwb_msgs::msg;
using uwb::dds::from_cdr;
using uwb::dds::to_cdr;

const std::string kTiers = std::string(UWB_REAL_DATA_DIR) + "/rosbag2_tiers_test1";

msg::RangeArray sample_round() {
  msg::RangeArray ra;
  ra.header().stamp().sec(1700000000);
  ra.header().stamp().nanosec(250);
  ra.header().frame_id("site1");
  ra.round(7);
  for (uint16_t i = 1; i <= 3; ++i) {
    msg::Range r;
    r.initiator(i);
    r.responder(static_cast<uint16_t>(i % 3 + 1));
    r.distance(4.25f * i);
    r.stddev(0.03f);
    r.samples(5);
    ra.ranges().push_back(r);
  }
  return ra;
}

template <typename PubSubType>
typename PubSubType::type first_message_of(const std::string& topic) {
  uwb::bag::BagReader reader(kTiers);
  reader.select({reader.find_topic(topic).value()});
  uwb::bag::BagMessage m;
  EXPECT_TRUE(reader.next(m));
  typename PubSubType::type out;
  EXPECT_TRUE(from_cdr<PubSubType>(m.data, out)) << topic;
  return out;
}

TEST(BagMessages, OurMessagesComeBackEqual) {
  uwb::test::TempDir dir("bag");
  const msg::RangeArray round = sample_round();
  msg::AnchorMap map;
  map.header().frame_id("site1");
  map.calibration_id(3);
  map.anchors().resize(2);
  map.anchors()[1].position().x(8.125);
  map.anchors()[1].covariance()[4] = 1e-4;
  {
    uwb::bag::BagWriter w(dir.file("b"));
    w.write(w.add_topic({"/uwb/ranges", "uwb_msgs/msg/RangeArray", "cdr", ""}), 1, to_cdr<msg::RangeArrayPubSubType>(round));
    w.write(w.add_topic({"/uwb/anchors", "uwb_msgs/msg/AnchorMap", "cdr", ""}), 2, to_cdr<msg::AnchorMapPubSubType>(map));
  }
  uwb::bag::BagReader reader(dir.file("b"));
  uwb::bag::BagMessage m;
  ASSERT_TRUE(reader.next(m));
  EXPECT_EQ(std::vector<uint8_t>(m.data.begin(), m.data.begin() + 4), (std::vector<uint8_t>{0, 1, 0, 0}));  // CDR_LE
  msg::RangeArray round_back;
  ASSERT_TRUE(from_cdr<msg::RangeArrayPubSubType>(m.data, round_back));
  EXPECT_EQ(round_back, round);
  ASSERT_TRUE(reader.next(m));
  msg::AnchorMap map_back;
  ASSERT_TRUE(from_cdr<msg::AnchorMapPubSubType>(m.data, map_back));
  EXPECT_EQ(map_back, map);
}

TEST(BagMessages, ACutMessageNeverDecodes) {
  const std::vector<uint8_t> whole = to_cdr<msg::RangeArrayPubSubType>(sample_round());
  for (std::size_t n = 0; n < whole.size(); ++n) {
    msg::RangeArray out;
    EXPECT_FALSE(from_cdr<msg::RangeArrayPubSubType>(whole.data(), n, out)) << n << " of " << whole.size();
  }
  std::vector<uint8_t> not_cdr = whole;
  not_cdr[1] = 0x11;  // an encapsulation that is not CDR
  msg::RangeArray out;
  EXPECT_FALSE(from_cdr<msg::RangeArrayPubSubType>(not_cdr, out));
}

TEST(BagMessages, TiersRangeDecodes) {
  const auto r = first_message_of<sensor_msgs::msg::RangePubSubType>("/uwb/tof/n_1/n_2/distance");
  EXPECT_EQ(r.header().stamp().sec(), 1678965826);
  EXPECT_EQ(r.header().stamp().nanosec(), 458517092u);
  EXPECT_EQ(r.header().frame_id(), "");
  EXPECT_EQ(r.radiation_type(), 0);
  EXPECT_EQ(r.field_of_view(), 0.0f);
  EXPECT_EQ(r.min_range(), 0.0f);
  EXPECT_EQ(r.max_range(), 0.0f);
  EXPECT_EQ(r.range(), 3.18f);
}

TEST(BagMessages, TiersPoseStampedDecodes) {
  const auto p = first_message_of<geometry_msgs::msg::PoseStampedPubSubType>("/vrpn_client_node/turtlebot1/pose");
  EXPECT_EQ(p.header().stamp().sec(), 1678965826);
  EXPECT_EQ(p.header().stamp().nanosec(), 445901856u);
  EXPECT_EQ(p.header().frame_id(), "world");
  EXPECT_DOUBLE_EQ(p.pose().position().x(), 0.42246824502944946);
  EXPECT_DOUBLE_EQ(p.pose().position().y(), -0.35556647181510925);
  EXPECT_DOUBLE_EQ(p.pose().position().z(), 0.1644013524055481);
  const auto& q = p.pose().orientation();
  EXPECT_DOUBLE_EQ(q.w(), 0.7491676211357117);
  EXPECT_NEAR(std::sqrt(q.x() * q.x() + q.y() * q.y() + q.z() * q.z() + q.w() * q.w()), 1.0, 1e-6);
}

TEST(BagMessages, EveryTiersMessageDecodesAsItsType) {
  uwb::bag::BagReader reader(kTiers);
  uwb::bag::BagMessage m;
  uint64_t ranges = 0, poses = 0;
  while (reader.next(m)) {
    const std::string& type = reader.topics()[m.topic].type;
    if (type == "sensor_msgs/msg/Range") {
      sensor_msgs::msg::Range r;
      ASSERT_TRUE(from_cdr<sensor_msgs::msg::RangePubSubType>(m.data, r)) << reader.topics()[m.topic].name;
      EXPECT_TRUE(r.range() > 0.0f && r.range() < 20.0f) << r.range();
      ++ranges;
    } else {
      geometry_msgs::msg::PoseStamped p;
      ASSERT_TRUE(from_cdr<geometry_msgs::msg::PoseStampedPubSubType>(m.data, p)) << reader.topics()[m.topic].name;
      ++poses;
    }
  }
  EXPECT_EQ(ranges, 16011u);
  EXPECT_EQ(ranges + poses, 23206u);
}

}  // namespace
