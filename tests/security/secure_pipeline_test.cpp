// With DDS Security on, the rightful participants still work: real uwb_calibrator and
// uwb_localizer processes with their identities; the test is the bridge (bridge identity: it
// receives the operator's START and answers with a round, then streams tag ranges) and the
// operator (uwb_ctl's identity: sends START, watches status, maps and fixes).
#include <gtest/gtest.h>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "domains.hpp"
#include "observed.hpp"
#include "process.hpp"
#include "security_keys.hpp"
#include "security_messages.hpp"
#include "uwb/dds/convert.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/writer.hpp"

namespace {
using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;
namespace st = msg::CalibrationStatus_Constants;
namespace sec = uwb::test::security;
using uwb::test::eventually;

TEST(SecurePipeline, RightfulParticipantsCalibrateAndLocalize) {
  const int domain = uwb::test::domain::kSecurityPipeline;
  uwb::test::TempDir dir("sec_pipeline");
  const std::string file = dir.write("d.yaml", sec::deployment_yaml(domain, sec::keys_section(sec::keys_dir())));
  const std::map<std::string, std::string> env{{"ROS_DOMAIN_ID", std::to_string(domain)}};
  uwb::test::Process cal("uwb_calibrator", {"--config", file}, dir.file("cal.log"), env);
  uwb::test::Process loc("uwb_localizer", {"--config", file}, dir.file("loc.log"), env);

  // The bridge's identity.
  uwb::dds::Participant bridge(sec::options_of(file, "uwb_bridge"));
  uwb::dds::Writer<msg::RangeArrayPubSubType> ranges(bridge, uwb::dds::kRanges);
  sec::Observed<uint32_t> starts_at_bridge;
  uwb::dds::Reader<msg::CalibrationCommandPubSubType> bridge_commands(
      bridge, uwb::dds::kCalibrationCommand, [&](const msg::CalibrationCommand& c) {
        if (c.command() == msg::CalibrationCommand_Constants::START) starts_at_bridge.add(c.request_id());
      });

  // The operator's identity (uwb_ctl).
  uwb::dds::Participant op(sec::options_of(file, "uwb_ctl"));
  uwb::dds::Writer<msg::CalibrationCommandPubSubType> commands(op, uwb::dds::kCalibrationCommand);
  sec::Observed<msg::AnchorMap> maps;
  sec::Observed<msg::CalibrationStatus> statuses;
  sec::Observed<msg::TagFix> fixes;
  uwb::dds::Reader<msg::AnchorMapPubSubType> map_reader(op, uwb::dds::kAnchors,
                                                         [&](const msg::AnchorMap& m) { maps.add(m); });
  uwb::dds::Reader<msg::CalibrationStatusPubSubType> status_reader(
      op, uwb::dds::kCalibrationStatusLog, [&](const msg::CalibrationStatus& s) { statuses.add(s); });
  uwb::dds::Reader<msg::TagFixPubSubType> fix_reader(op, uwb::dds::kTags, [&](const msg::TagFix& f) { fixes.add(f); });

  // Authentication handshakes first: the calibrator and the localizer read ranges, the calibrator
  // and the bridge read commands; the calibrator's IDLE status (transient local) has arrived.
  ASSERT_TRUE(eventually(
      [&] {
        return ranges.matched_readers() >= 2 && commands.matched_readers() >= 2 && fix_reader.matched_writers() >= 1 &&
               map_reader.matched_writers() >= 1 && statuses.size() >= 1;
      },
      40s))
      << "ranges readers " << ranges.matched_readers() << ", command readers " << commands.matched_readers()
      << " (the bridge's command reader: " << bridge_commands.matched_writers() << " writers), fix writers "
      << fix_reader.matched_writers() << ", map writers " << map_reader.matched_writers() << ", statuses "
      << statuses.size()
      << "\n--- calibrator\n" << cal.output() << "\n--- localizer\n" << loc.output();

  // Operator START -> the bridge sees it -> the bridge's round -> the map of that request.
  const uint32_t request = 4242;
  ASSERT_TRUE(commands.publish(sec::start_command(request)));
  ASSERT_TRUE(eventually([&] { return starts_at_bridge.any([&](uint32_t id) { return id == request; }); }, 10s));
  ASSERT_TRUE(eventually([&] { return statuses.any([&](const auto& s) { return s.request_id() == request && s.state() == st::MEASURING; }); }, 10s));
  ASSERT_TRUE(ranges.publish(sec::round_of(1)));
  ASSERT_TRUE(eventually([&] { return maps.any([&](const auto& m) { return m.request_id() == request; }); }, 15s))
      << cal.output();
  EXPECT_TRUE(eventually([&] { return statuses.any([&](const auto& s) { return s.request_id() == request && s.state() == st::DONE; }); }, 5s));
  msg::AnchorMap map;
  for (const auto& m : maps.snapshot())
    if (m.request_id() == request) map = m;
  ASSERT_EQ(map.anchors().size(), sec::kTruth.size());
  for (size_t i = 0; i < sec::kTruth.size(); ++i) {
    EXPECT_EQ(map.anchors()[i].id(), static_cast<uint16_t>(i + 1));
    EXPECT_LT((uwb::dds::to_vector(map.anchors()[i].position()) - sec::kTruth[i]).norm(), 0.15) << "anchor " << i + 1;
  }

  // Tag ranges from the bridge -> a fix from the localizer against that map.
  const Eigen::Vector3d tag(3.1, 2.7, 0.0);
  ASSERT_TRUE(eventually(
      [&] {
        ranges.publish(sec::tag_ranges(0x1A01, tag));
        return fixes.size() > 0;
      },
      15s))
      << loc.output();
  const msg::TagFix fix = fixes.snapshot().back();
  EXPECT_EQ(fix.tag(), 0x1A01);
  EXPECT_EQ(fix.calibration_id(), map.calibration_id());
  EXPECT_LT((uwb::dds::to_vector(fix.position()) - tag).head<2>().norm(), 0.2);
  EXPECT_TRUE(cal.running()) << cal.output();
  EXPECT_TRUE(loc.running()) << loc.output();
}

}  // namespace
