// uwb::dds::group_tag_updates: one update per tag in ascending tag order, ranges in the sample's
// order, the first range's stamp (else the header's), anchor-anchor ranges counted and left out;
// the same for the localizer's and the calibrator's update types, with the caller's buffers reused.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "uwb/calibration/map_refiner.hpp"
#include "uwb/dds/tag_updates.hpp"
#include "uwb/localization/tag_pipeline.hpp"

namespace uwb::dds {
namespace {

namespace msg = uwb_msgs::msg;

builtin_interfaces::msg::Time stamp(int32_t sec, uint32_t nanosec) {
  builtin_interfaces::msg::Time t;
  t.sec(sec);
  t.nanosec(nanosec);
  return t;
}

msg::Range range(uint16_t initiator, uint16_t responder, float distance,
                 uint8_t kind = msg::Range_Constants::KIND_ANCHOR_TAG, builtin_interfaces::msg::Time at = stamp(0, 0)) {
  msg::Range r;
  r.initiator(initiator);
  r.responder(responder);
  r.distance(distance);
  r.stddev(0.05f);
  r.kind(kind);
  r.stamp(at);
  return r;
}

msg::RangeArray sample() {
  msg::RangeArray s;
  s.header().stamp(stamp(100, 500000000));
  s.ranges().push_back(range(0x1A02, 1, 2.0f, msg::Range_Constants::KIND_ANCHOR_TAG, stamp(99, 250000000)));
  s.ranges().push_back(range(1, 2, 8.0f, msg::Range_Constants::KIND_ANCHOR_ANCHOR));
  s.ranges().push_back(range(0x1A01, 3, 3.0f));
  s.ranges().push_back(range(0x1A02, 2, 2.5f, msg::Range_Constants::KIND_ANCHOR_TAG, stamp(99, 900000000)));
  s.ranges().push_back(range(0x1A00, 1, 1.0f));
  s.ranges().push_back(range(0x1A01, 1, 3.5f));
  return s;
}

template <class Update>
void check(const std::vector<Update>& u) {
  ASSERT_EQ(u.size(), 3u);
  EXPECT_EQ(u[0].tag, 0x1A00);
  EXPECT_EQ(u[1].tag, 0x1A01);
  EXPECT_EQ(u[2].tag, 0x1A02);
  EXPECT_DOUBLE_EQ(u[1].stamp_s, 100.5);  // unstamped ranges: the header's stamp
  EXPECT_DOUBLE_EQ(u[2].stamp_s, 99.25);  // the tag's first range's own stamp
  ASSERT_EQ(u[1].ranges.size(), 2u);
  ASSERT_EQ(u[2].ranges.size(), 2u);
  EXPECT_DOUBLE_EQ(u[1].ranges[0].distance_m, 3.0);
  EXPECT_DOUBLE_EQ(u[1].ranges[1].distance_m, 3.5);
  EXPECT_DOUBLE_EQ(u[2].ranges[1].distance_m, 2.5);
  EXPECT_FLOAT_EQ(static_cast<float>(u[2].ranges[1].stddev_m), 0.05f);
}

TEST(TagUpdates, GroupsByTagForTheLocalizer) {
  std::vector<localization::TagUpdate> updates;
  std::vector<builtin_interfaces::msg::Time> stamps;
  EXPECT_EQ(group_tag_updates(sample(), updates, &stamps), 1u);
  check(updates);
  EXPECT_EQ(updates[1].ranges[0].responder, 3);
  ASSERT_EQ(stamps.size(), 3u);
  EXPECT_EQ(stamps[1], stamp(100, 500000000));
  EXPECT_EQ(stamps[2], stamp(99, 250000000));
  EXPECT_EQ(stamps[0], stamp(100, 500000000));
}

TEST(TagUpdates, GroupsByTagForTheCalibrator) {
  std::vector<calibration::TagUpdate> updates;
  EXPECT_EQ(group_tag_updates(sample(), updates), 1u);
  check(updates);
  EXPECT_EQ(updates[1].ranges[0].anchor, 3);
}

TEST(TagUpdates, ReusesTheCallersBuffers) {
  std::vector<localization::TagUpdate> updates;
  std::vector<builtin_interfaces::msg::Time> stamps;
  const auto buffers = [&] {
    std::set<const localization::TagRange*> b;
    for (const auto& u : updates) b.insert(u.ranges.data());
    return b;
  };
  // Once every entry has held the largest update, the same tags again reuse those buffers (in
  // another order: each new tag takes the first unused entry).
  group_tag_updates(sample(), updates, &stamps);
  group_tag_updates(sample(), updates, &stamps);
  const auto grown = buffers();
  for (int k = 0; k < 3; ++k) {
    group_tag_updates(sample(), updates, &stamps);
    check(updates);
    EXPECT_EQ(buffers(), grown);
  }
  // Fewer tags, and no anchor-tag range at all.
  msg::RangeArray one;
  one.ranges().push_back(range(7, 1, 1.0f));
  one.ranges().push_back(range(7, 2, 2.0f));
  group_tag_updates(one, updates, &stamps);
  ASSERT_EQ(updates.size(), 1u);
  EXPECT_EQ(updates[0].tag, 7);
  EXPECT_EQ(updates[0].ranges.size(), 2u);
  msg::RangeArray anchors_only;
  anchors_only.ranges().push_back(range(1, 2, 8.0f, msg::Range_Constants::KIND_ANCHOR_ANCHOR));
  EXPECT_EQ(group_tag_updates(anchors_only, updates, &stamps), 1u);
  EXPECT_TRUE(updates.empty());
  EXPECT_TRUE(stamps.empty());
}

}  // namespace
}  // namespace uwb::dds
