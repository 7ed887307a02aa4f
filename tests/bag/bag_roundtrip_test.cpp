// BagWriter -> BagReader: the messages come back byte for byte in time order, metadata.yaml counts
// them, the tables are rosbag2's (the same CREATE statements as the bag rosbag2 wrote in
// tests/data/real), and a bag is readable after every flush while it is still being written.
#include <algorithm>
#include <map>

#include <gtest/gtest.h>

#include "bag_test_util.hpp"
#include "process.hpp"
#include "uwb/bag/bag_error.hpp"
#include "uwb/bag/bag_reader.hpp"

namespace {
namespace fs = std::filesystem;
using uwb::bag::BagMessage;
using uwb::bag::BagReader;
using uwb::bag::BagWriter;

std::vector<uwb::test::MadeUpMessage> in_time_order(std::vector<uwb::test::MadeUpMessage> v) {
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.timestamp_ns < b.timestamp_ns; });
  return v;
}

TEST(BagRoundTrip, MessagesComeBackInTimeOrder) {
  uwb::test::TempDir dir("bag");
  const auto written = in_time_order(uwb::test::write_made_up_bag(dir.file("run1"), 300));
  BagReader reader(dir.file("run1"));
  ASSERT_EQ(reader.topics().size(), 3u);
  EXPECT_EQ(reader.topics()[1].name, "/b/c");
  EXPECT_EQ(reader.topics()[1].type, "pkg/msg/B");
  EXPECT_EQ(reader.metadata().relative_file_paths, std::vector<std::string>{"run1_0.db3"});
  EXPECT_EQ(reader.metadata().message_count, 300u);
  EXPECT_EQ(reader.metadata().starting_time_ns, written.front().timestamp_ns);
  EXPECT_EQ(reader.metadata().duration_ns, written.back().timestamp_ns - written.front().timestamp_ns);
  std::map<std::size_t, uint64_t> per_topic;
  BagMessage m;
  std::size_t i = 0;
  for (; reader.next(m); ++i) {
    ASSERT_LT(i, written.size());
    EXPECT_EQ(static_cast<int64_t>(m.topic) + 1, written[i].topic_id) << i;
    EXPECT_EQ(m.timestamp_ns, written[i].timestamp_ns) << i;
    EXPECT_EQ(m.data, written[i].data) << i;
    ++per_topic[m.topic];
  }
  EXPECT_EQ(i, written.size());
  for (std::size_t t = 0; t < 3; ++t) EXPECT_EQ(reader.metadata().topics[t].message_count, per_topic[t]);
  EXPECT_NO_THROW(reader.check_counts());
  reader.rewind();
  ASSERT_TRUE(reader.next(m));
  EXPECT_EQ(m.timestamp_ns, written.front().timestamp_ns);
}

TEST(BagRoundTrip, SelectReadsOnlyThoseTopics) {
  uwb::test::TempDir dir("bag");
  const auto written = in_time_order(uwb::test::write_made_up_bag(dir.file("run1"), 200));
  BagReader reader(dir.file("run1"));
  reader.select({*reader.find_topic("/d")});
  BagMessage m;
  std::vector<int64_t> got, want;
  while (reader.next(m)) {
    EXPECT_EQ(m.topic, 2u);
    got.push_back(m.timestamp_ns);
  }
  for (const auto& w : written)
    if (w.topic_id == 3) want.push_back(w.timestamp_ns);
  EXPECT_EQ(got, want);
  EXPECT_FALSE(reader.find_topic("/nope").has_value());
  EXPECT_THROW(reader.select({7}), uwb::bag::BagError);
}

TEST(BagRoundTrip, TablesAreThoseRosbag2Writes) {
  uwb::test::TempDir dir("bag");
  uwb::test::write_made_up_bag(dir.file("run1"), 10);
  const std::string schema = "SELECT type, name, sql FROM sqlite_master ORDER BY name";
  const auto ours = uwb::test::sqlite_rows(dir.file("run1/run1_0.db3"), schema);
  const auto rosbag2 =
      uwb::test::sqlite_rows(fs::path(UWB_REAL_DATA_DIR) / "rosbag2_tiers_test1/test1_0.db3", schema);
  ASSERT_EQ(rosbag2.size(), 3u);
  EXPECT_EQ(ours, rosbag2);
  const auto topics = uwb::test::sqlite_rows(dir.file("run1/run1_0.db3"),
                                             "SELECT id, name, type, serialization_format FROM topics ORDER BY id");
  ASSERT_EQ(topics.size(), 3u);
  EXPECT_EQ(topics[1], (std::vector<std::string>{"2", "/b/c", "pkg/msg/B", "cdr"}));
}

TEST(BagRoundTrip, ReadableAfterEveryFlushWhileWriting) {
  uwb::test::TempDir dir("bag");
  BagWriter w(dir.file("live"));
  const int64_t a = w.add_topic({"/a", "pkg/msg/A", "cdr", ""});
  const std::vector<uint8_t> data{0, 1, 0, 0, 42};
  for (int round = 1; round <= 3; ++round) {
    for (int i = 0; i < 10; ++i) w.write(a, 1000 * round + i, data);
    w.flush();
    w.write(a, 1000 * round + 99, data);  // not flushed: in neither the files nor metadata.yaml yet
    BagReader reader(dir.file("live"));
    EXPECT_NO_THROW(reader.check_counts());
    EXPECT_EQ(reader.metadata().message_count, static_cast<uint64_t>(11 * round - 1));
    w.flush();
  }
  EXPECT_EQ(w.add_topic({"/a", "pkg/msg/A", "cdr", ""}), a);
  EXPECT_THROW(w.add_topic({"/a", "pkg/msg/B", "cdr", ""}), uwb::bag::BagError);
  EXPECT_THROW(w.write(9, 0, data), uwb::bag::BagError);
}

TEST(BagRoundTrip, RefusesAnExistingFolder) {
  uwb::test::TempDir dir("bag");
  { BagWriter w(dir.file("run1")); }
  try {
    BagWriter again(dir.file("run1"));
    FAIL() << "an existing bag was overwritten";
  } catch (const uwb::bag::BagError& e) {
    EXPECT_NE(std::string(e.what()).find("already exists"), std::string::npos) << e.what();
  }
  BagReader empty(dir.file("run1/"));  // a trailing slash names the same bag
  BagMessage m;
  EXPECT_FALSE(empty.next(m));
  EXPECT_EQ(empty.name(), "run1");
}

}  // namespace
