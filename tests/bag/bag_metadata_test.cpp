// metadata.yaml and the offered QoS profiles: the text rosbag2 writes (compared with the bag
// rosbag2 wrote in tests/data/real), versions 4 and 5, and one-line errors naming the key.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "uwb/bag/bag_error.hpp"
#include "uwb/bag/metadata.hpp"
#include "uwb/bag/qos_profile.hpp"

namespace {
namespace bag = uwb::bag;

const std::string kTiers = std::string(UWB_REAL_DATA_DIR) + "/rosbag2_tiers_test1";

std::string error_of(const std::string& yaml) {
  try {
    bag::parse_metadata(yaml, "b/metadata.yaml");
  } catch (const bag::BagError& e) {
    return e.what();
  }
  return "";
}

TEST(BagMetadata, ReadsRosbag2sVersion4) {
  const bag::Metadata m = bag::read_metadata(kTiers);
  EXPECT_EQ(m.version, 4);
  EXPECT_EQ(m.storage_identifier, "sqlite3");
  EXPECT_EQ(m.relative_file_paths, std::vector<std::string>{"test1_0.db3"});
  EXPECT_EQ(m.duration_ns, 34249698194);
  EXPECT_EQ(m.starting_time_ns, 1684138324749786720);
  EXPECT_EQ(m.message_count, 23206u);
  ASSERT_EQ(m.topics.size(), 63u);
  EXPECT_EQ(m.topics[0].topic.name, "/uwb/tof/n_1/n_2/distance");
  EXPECT_EQ(m.topics[0].topic.type, "sensor_msgs/msg/Range");
  EXPECT_EQ(m.topics[0].message_count, 251u);
  EXPECT_TRUE(m.files.empty());  // version 5 on
  EXPECT_TRUE(m.compression_format.empty());
}

TEST(BagMetadata, WritesVersion5AndReadsItBack) {
  bag::Metadata m;
  m.relative_file_paths = {"run1_0.db3"};
  m.starting_time_ns = 1700000000123456789;
  m.duration_ns = 60000000000;
  m.message_count = 3;
  m.topics = {{{"/uwb/ranges", "uwb_msgs/msg/RangeArray", "cdr", bag::offered_qos_profiles_yaml({{}})}, 3}};
  m.files = {{"run1_0.db3", m.starting_time_ns, m.duration_ns, 3}};
  const std::string text = bag::emit_metadata(m);
  EXPECT_EQ(text.rfind("rosbag2_bagfile_information:\n  version: 5\n", 0), 0u) << text;
  const bag::Metadata back = bag::parse_metadata(text, "run1/metadata.yaml");
  EXPECT_EQ(back.version, 5);
  EXPECT_EQ(bag::emit_metadata(back), text);
  ASSERT_EQ(back.files.size(), 1u);
  EXPECT_EQ(back.files[0].starting_time_ns, 1700000000123456789);
  EXPECT_EQ(back.topics[0].topic.offered_qos_profiles, m.topics[0].topic.offered_qos_profiles);
}

TEST(BagMetadata, ErrorsNameTheKey) {
  EXPECT_EQ(error_of("[1, 2"), "b/metadata.yaml: not valid YAML: end of sequence flow not found");
  EXPECT_EQ(error_of("a: 1"), "b/metadata.yaml: metadata.rosbag2_bagfile_information: missing");
  std::ifstream in(kTiers + "/metadata.yaml");
  std::stringstream tiers;
  tiers << in.rdbuf();
  std::string text = tiers.str();
  const std::string no_type = std::string(text).replace(text.find("type: sensor_msgs/msg/Range"), 27, "kind: x");
  EXPECT_EQ(error_of(no_type),
            "b/metadata.yaml: rosbag2_bagfile_information.topics_with_message_count[0].topic_metadata.type: missing");
  const std::string v12 = std::string(text).replace(text.find("version: 4"), 10, "version: 12");
  EXPECT_EQ(error_of(v12), "b/metadata.yaml: rosbag2_bagfile_information.version: 12 is not 1..9");
  const std::string bad_count = std::string(text).replace(text.find("message_count: 23206"), 20, "message_count: -3");
  EXPECT_EQ(error_of(bad_count), "b/metadata.yaml: rosbag2_bagfile_information.message_count: not a valid value");
  EXPECT_EQ(error_of(text), "");
}

TEST(BagMetadata, MissingMetadataSaysSo) {
  try {
    bag::read_metadata("/nonexistent/bag");
    FAIL();
  } catch (const bag::BagError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/bag: no such bag (a rosbag2 bag is a folder)");
  }
}

TEST(BagQos, TheTextRosbag2Writes) {
  // rosbag2 (Humble) for a ROS 2 default publisher: keep last 10, reliable, volatile.
  const bag::Metadata tiers = bag::read_metadata(kTiers);
  const std::string& recorded = tiers.topics[0].topic.offered_qos_profiles;
  EXPECT_EQ(bag::offered_qos_profiles_yaml({bag::QosProfile{}}), recorded);
  const auto profiles = bag::parse_offered_qos_profiles(recorded, "t");
  ASSERT_EQ(profiles.size(), 1u);
  EXPECT_EQ(profiles[0].history, bag::History::KeepLast);
  EXPECT_EQ(profiles[0].depth, 10);
  EXPECT_EQ(profiles[0].reliability, bag::Reliability::Reliable);
  EXPECT_EQ(profiles[0].durability, bag::Durability::Volatile);
  EXPECT_EQ(profiles[0].liveliness, bag::Liveliness::Automatic);
  EXPECT_EQ(profiles[0].deadline, bag::QosDuration{});
}

TEST(BagQos, RoundTripAndErrors) {
  bag::QosProfile latched;
  latched.depth = 1;
  latched.durability = bag::Durability::TransientLocal;
  bag::QosProfile sensor;
  sensor.depth = 5;
  sensor.reliability = bag::Reliability::BestEffort;
  sensor.deadline = {0, 100000000};
  const auto back = bag::parse_offered_qos_profiles(bag::offered_qos_profiles_yaml({latched, sensor}), "t");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].durability, bag::Durability::TransientLocal);
  EXPECT_EQ(back[0].depth, 1);
  EXPECT_EQ(back[1].reliability, bag::Reliability::BestEffort);
  EXPECT_EQ(back[1].deadline, (bag::QosDuration{0, 100000000}));
  EXPECT_TRUE(bag::parse_offered_qos_profiles("", "t").empty());
  EXPECT_THROW(bag::parse_offered_qos_profiles("- reliability: 9", "t"), bag::BagError);
  EXPECT_THROW(bag::parse_offered_qos_profiles("history: 1", "t"), bag::BagError);
  EXPECT_THROW(bag::parse_offered_qos_profiles("- [", "t"), bag::BagError);
}

}  // namespace
