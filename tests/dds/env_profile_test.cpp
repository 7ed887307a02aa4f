// FASTRTPS_DEFAULT_PROFILES_FILE (Fast DDS 2.9's variable) keeps working: its default participant
// profile really applies, and a topic profile it defines wins over ours. ctest sets the variable
// to env_profiles.xml for this executable alone.
#include <cstdlib>

#include <gtest/gtest.h>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>

#include "domains.hpp"
#include "uwb/dds/writer.hpp"

namespace {
namespace fdds = eprosima::fastdds::dds;

TEST(EnvProfiles, DefaultParticipantProfileAndTopicProfileApply) {
  ASSERT_NE(std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"), nullptr) << "run through ctest";
  uwb::dds::ParticipantOptions o;
  o.domain_id = uwb::test::domain::kDdsLayerEnvProfile;
  uwb::dds::Participant p(o);
  const auto qos = p.get()->get_qos();
  // env_profiles.xml sets a 7 s lease duration and UDP only in its default participant profile.
  EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.leaseDuration.seconds, 7);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  // ... and overrides ranges_writer's depth to 33, while anchors_writer stays ours.
  uwb::dds::Writer<uwb_msgs::msg::RangeArrayPubSubType> ranges(p, uwb::dds::kRanges);
  EXPECT_EQ(ranges.raw()->get_qos().history().depth, 33);
  uwb::dds::Writer<uwb_msgs::msg::AnchorMapPubSubType> anchors(p, uwb::dds::kAnchors);
  EXPECT_EQ(anchors.raw()->get_qos().durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(anchors.raw()->get_qos().history().depth, 1);
}

}  // namespace
