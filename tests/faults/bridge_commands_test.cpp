// Bad commands to the real uwb_bridge: command codes other than START and ABORT are counted and
// ignored (nothing is written to the device), ABORT with no round running is harmless, and the
// bridge still executes the next START: the round of the emulated TIERS anchor arrives.
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

#include "domains.hpp"
#include "process.hpp"
#include "summary_line.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/writer.hpp"

namespace {
using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;
using uwb::test::eventually;

std::string deployment(int domain, const uwb::test::TempDir& dir) {
  return "domain_id: " + std::to_string(domain) +
         "\nnetwork: faultnet\nanchors:\n  - id: 1\n  - id: 2\n  - id: 3\n"
         "calibrator:\n  dimensions: 2\n  period_s: 0\n  round_timeout_s: 5\n"
         "devices:\n  - {port: " + dir.file("anchor1") + ", protocol: tiers-autocal, role: anchor, id: 1}\n"
         "sim:\n  seed: 3\n  step_s: 0.5\n  steps: 0\n  anchors:\n"
         "    - {id: 1, position: [0, 0, 0.3], motion: static}\n"
         "    - {id: 2, position: [6, 0, 0.3], motion: static}\n"
         "    - {id: 3, position: [3, 5, 0.3], motion: static}\n";
}

TEST(BridgeBadInput, UnknownCommandCodesAreCountedAndIgnored) {
  const int domain = uwb::test::domain::kFaultsBridgeCommands;
  uwb::test::TempDir dir("faults_bridge_cmd");
  const std::string cfg = dir.write("d.yaml", deployment(domain, dir));
  const std::map<std::string, std::string> env{{"ROS_DOMAIN_ID", std::to_string(domain)}};
  uwb::dds::ParticipantOptions po;
  po.domain_id = domain;
  po.name = "faults_bridge_commands_test";
  uwb::dds::Participant participant(po);
  uwb::dds::Writer<msg::CalibrationCommandPubSubType> commands(participant, uwb::dds::kCalibrationCommand);
  std::mutex mutex;
  std::vector<msg::RangeArray> rounds;
  uwb::dds::Reader<msg::RangeArrayPubSubType> ranges(participant, uwb::dds::kRanges, [&](const msg::RangeArray& r) {
    std::lock_guard<std::mutex> l(mutex);
    if (r.round() != 0) rounds.push_back(r);
  });
  auto round_count = [&] {
    std::lock_guard<std::mutex> l(mutex);
    return rounds.size();
  };
  auto send = [&](uint8_t code, uint32_t request) {
    msg::CalibrationCommand c;
    c.header(uwb::dds::make_header("faultnet"));
    c.command(code);
    c.request_id(request);
    return commands.publish(c);
  };

  uwb::test::Process sim("uwb_sim", {"--config", cfg}, dir.file("sim.log"), env);
  ASSERT_TRUE(eventually([&] { return std::filesystem::exists(dir.file("anchor1")); }, 10s)) << sim.output();
  uwb::test::Process bridge("uwb_bridge", {"--config", cfg}, dir.file("bridge.log"), env);
  ASSERT_TRUE(eventually([&] { return commands.matched_readers() > 0 && ranges.matched_writers() > 0; }, 15s))
      << bridge.output();
  ASSERT_TRUE(eventually([&] { return bridge.output().find("anchor1: idle") != std::string::npos; }, 10s))
      << bridge.output();
  // Our writer has matched the bridge's command reader; the reader matches our writer on its own
  // side of discovery, and a volatile reader drops what was written before that (seen once in a
  // loaded full run). A second is plenty on loopback.
  std::this_thread::sleep_for(1s);

  ASSERT_TRUE(send(5, 1));
  ASSERT_TRUE(send(200, 2));
  ASSERT_TRUE(send(msg::CalibrationCommand_Constants::ABORT, 3));  // nothing running
  std::this_thread::sleep_for(1500ms);
  EXPECT_EQ(round_count(), 0u) << "an unknown command started a round\n" << bridge.output();

  ASSERT_TRUE(send(msg::CalibrationCommand_Constants::START, 4));
  ASSERT_TRUE(eventually([&] { return round_count() == 1; }, 10s)) << bridge.output() << sim.output();
  {
    std::lock_guard<std::mutex> l(mutex);
    EXPECT_EQ(rounds[0].ranges().size(), 6u) << "3 anchors: 6 ordered pairs";
  }
  EXPECT_EQ(bridge.stop(), 0) << bridge.output();
  const std::string log = bridge.output();
  EXPECT_EQ(uwb::test::last_count(log, "unknown commands"), 2) << log;
  EXPECT_NE(log.find("command code 5 (request 1) ignored"), std::string::npos) << log;
  EXPECT_NE(log.find("command code 200 (request 2) ignored"), std::string::npos) << log;
  sim.stop();
}

}  // namespace
