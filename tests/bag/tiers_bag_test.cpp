// The real ROS 2 bag rosbag2 wrote of the TIERS recording (tests/data/real/rosbag2_tiers_test1):
// every topic holds the messages its metadata.yaml counts, all 23206 come in time order, and the
// first range of /uwb/tof/n_1/n_2/distance is the one sqlite3 itself returns.
#include <map>

#include <gtest/gtest.h>

#include "bag_test_util.hpp"
#include "uwb/bag/bag_reader.hpp"

namespace {

const std::string kTiers = std::string(UWB_REAL_DATA_DIR) + "/rosbag2_tiers_test1";

TEST(TiersBag, EveryTopicAndCountAsInItsMetadata) {
  uwb::bag::BagReader reader(kTiers);
  ASSERT_EQ(reader.topics().size(), 63u);
  int ranges = 0, poses = 0;
  for (const auto& t : reader.topics()) {
    ranges += t.type == "sensor_msgs/msg/Range";
    poses += t.type == "geometry_msgs/msg/PoseStamped";
  }
  EXPECT_EQ(ranges, 56);
  EXPECT_EQ(poses, 7);
  const std::vector<uint64_t> counts = reader.count_messages();
  uint64_t total = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    EXPECT_EQ(counts[i], reader.metadata().topics[i].message_count) << reader.topics()[i].name;
    total += counts[i];
  }
  EXPECT_EQ(total, 23206u);
  EXPECT_NO_THROW(reader.check_counts());

  uwb::bag::BagMessage m;
  std::vector<uint64_t> seen(counts.size(), 0);
  int64_t last = 0;
  uint64_t n = 0;
  while (reader.next(m)) {
    EXPECT_GE(m.timestamp_ns, last);
    last = m.timestamp_ns;
    ++seen[m.topic];
    ++n;
  }
  EXPECT_EQ(n, 23206u);
  EXPECT_EQ(seen, counts);
  EXPECT_EQ(last, reader.metadata().starting_time_ns + reader.metadata().duration_ns);
}

TEST(TiersBag, FirstRangeOfN1N2IsTheFilesFirst) {
  uwb::bag::BagReader reader(kTiers);
  const auto topic = reader.find_topic("/uwb/tof/n_1/n_2/distance");
  ASSERT_TRUE(topic.has_value());
  reader.select({*topic});
  uwb::bag::BagMessage m;
  ASSERT_TRUE(reader.next(m));
  EXPECT_EQ(m.topic, *topic);
  EXPECT_EQ(m.timestamp_ns, 1684138324757263793);
  const auto rows = uwb::test::sqlite_rows(
      kTiers + "/test1_0.db3",
      "SELECT m.timestamp, hex(m.data) FROM messages m JOIN topics t ON m.topic_id = t.id "
      "WHERE t.name = '/uwb/tof/n_1/n_2/distance' ORDER BY m.timestamp LIMIT 1");
  ASSERT_EQ(rows.size(), 1u);
  std::string hex;
  for (uint8_t b : m.data) {
    static const char* digits = "0123456789ABCDEF";
    hex += digits[b >> 4];
    hex += digits[b & 15];
  }
  EXPECT_EQ(rows[0][1], hex);
  EXPECT_EQ(hex, "0001000042FC1264646A541B01000000000000000000000000000000000000001F854B40");
}

}  // namespace
