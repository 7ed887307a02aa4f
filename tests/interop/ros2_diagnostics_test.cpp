// /diagnostics as a ROS 2 tool (rqt_robot_monitor, a diagnostic aggregator) on Cyclone DDS reads it
// from the real processes: uwb_sim's emulated devices, one uwb_bridge, uwb_calibrator and
// uwb_localizer. Each participant reports at 1 Hz under its name; the origin anchor's device is OK,
// shows ERROR within 2 s of being unplugged, and OK again after it is back.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "cyclone_participant.hpp"
#include "cyclone_types.hpp"
#include "domains.hpp"
#include "process.hpp"
#include "ros2_cyclone_node.hpp"
#include "uwb/dds/topics.hpp"

namespace uwb::interop {
namespace {

using namespace std::chrono_literals;
using CArray = diagnostic_msgs_msg_dds__DiagnosticArray_;
using CStatus = diagnostic_msgs_msg_dds__DiagnosticStatus_;
constexpr int kDomain = test::domain::kRos2ClientDiagnostics;

std::string deployment(const std::string& dir) {
  std::ostringstream y;
  y << "domain_id: " << kDomain << "\nnetwork: diag\n"
    << "anchors:\n  - {id: 1}\n  - {id: 2}\n  - {id: 3}\n"
    << "calibrator: {dimensions: 2, measurements_per_pair: 3, estimate_bias: false, period_s: 0}\n"
    << "localizer: {dimensions: 2}\ndevices:\n";
  for (int i = 1; i <= 3; ++i)
    y << "  - {port: " << dir << "/anchor" << i << ", protocol: tiers-autocal, role: anchor, id: " << i << "}\n";
  y << "sim:\n  seed: 1\n  step_s: 0.5\n  steps: 0\n  anchors:\n"
    << "    - {id: 1, position: [0, 0, 0]}\n    - {id: 2, position: [6, 0, 0]}\n    - {id: 3, position: [3, 5, 0]}\n";
  return y.str();
}

struct Seen {
  uint8_t level = 0;
  std::string message, hardware_id;
  std::map<std::string, std::string> values;
};

// The next status named `name` from any participant, within `timeout`.
std::optional<Seen> next_status(CycloneReader<CArray>& reader, const std::string& name,
                                std::chrono::milliseconds timeout) {
  std::optional<Seen> found;
  take_until(reader, timeout, [&](const CArray& a) {
    for (uint32_t i = 0; i < a.status._length; ++i) {
      const CStatus& s = a.status._buffer[i];
      if (name != s.name) continue;
      Seen seen{s.level, s.message, s.hardware_id, {}};
      for (uint32_t k = 0; k < s.values._length; ++k) seen.values[s.values._buffer[k].key] = s.values._buffer[k].value;
      found = seen;
      return true;
    }
    return false;
  });
  return found;
}

// Waits until the status named `name` has `level`; the last one seen otherwise.
std::optional<Seen> status_with_level(CycloneReader<CArray>& reader, const std::string& name, uint8_t level,
                                      std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  std::optional<Seen> last;
  while (std::chrono::steady_clock::now() < until) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
    if (auto s = next_status(reader, name, left)) {
      last = s;
      if (s->level == level) return s;
    }
  }
  return last;
}

TEST(Ros2Diagnostics, EveryParticipantReportsAndAnUnpluggedDeviceIsAnError) {
  test::TempDir dir("ros2_diag");
  const std::string file = dir.write("d.yaml", deployment(dir.path()));
  // Loopback only, as the Cyclone participant (tests/interop/cyclone_participant.cpp).
  const std::map<std::string, std::string> env{{"ROS_DOMAIN_ID", std::to_string(kDomain)}, {"ROS_LOCALHOST_ONLY", "1"}};
  test::Process sim("uwb_sim", {"--config", file, "--control", dir.file("control")}, dir.file("sim.log"), env);
  ASSERT_TRUE(test::eventually([&] { return sim.output().find("uwb_sim: ready") != std::string::npos; }, 15s));
  test::Process bridge("uwb_bridge", {"--config", file}, dir.file("bridge.log"), env);
  test::Process cal("uwb_calibrator", {"--config", file}, dir.file("cal.log"), env);
  test::Process loc("uwb_localizer", {"--config", file}, dir.file("loc.log"), env);
  // The Cyclone participant comes after the processes' endpoints (see ros2_client_test.cpp).
  ASSERT_TRUE(test::eventually([&] {
    for (auto* p : {&bridge, &cal, &loc})
      if (p->output().find("running on domain") == std::string::npos) return false;
    return true;
  }, 15s));

  CycloneParticipant cyclone(kDomain);
  CycloneReader<CArray> diagnostics(cyclone, diagnostic_msgs_msg_dds__DiagnosticArray__desc,
                                    dds::wire_topic_name(dds::kDiagnostics.ros_name), RosQos::kDefault);
  const std::string origin = dir.file("anchor1");
  const std::string device = "uwb_bridge: anchor 1 (" + origin + ")";
  auto ok = status_with_level(diagnostics, device, 0, 15s);
  ASSERT_TRUE(ok && ok->level == 0) << "matched " << diagnostics.matched_writers() << " writers; last: "
                                    << (ok ? ok->message : "none") << "\n" << bridge.output();
  EXPECT_EQ(ok->hardware_id, origin);
  EXPECT_EQ(ok->values["origin"], "true");
  EXPECT_EQ(ok->values["connected"], "true");
  EXPECT_EQ(ok->values["protocol"], "tiers-autocal");
  const auto calibrator = next_status(diagnostics, "uwb_calibrator: diag", 5s);
  ASSERT_TRUE(calibrator) << cal.output();
  EXPECT_EQ(calibrator->message, "no anchor map yet");
  const auto localizer = next_status(diagnostics, "uwb_localizer: diag", 5s);
  ASSERT_TRUE(localizer) << loc.output();
  EXPECT_EQ(localizer->values.at("calibration_id"), "none");

  std::ofstream(dir.file("control")) << "vanish " << origin << " 4\n";
  const auto unplugged_at = std::chrono::steady_clock::now();
  const auto error = status_with_level(diagnostics, device, 2, 5s);
  ASSERT_TRUE(error && error->level == 2) << bridge.output();
  EXPECT_LE(std::chrono::steady_clock::now() - unplugged_at, 2s);
  EXPECT_EQ(error->values.at("connected"), "false");
  EXPECT_NE(error->message.find("missing"), std::string::npos) << error->message;
  ok = status_with_level(diagnostics, device, 0, 10s);
  ASSERT_TRUE(ok && ok->level == 0) << bridge.output();
  EXPECT_EQ(ok->values["reopens"], "1");
}

}  // namespace
}  // namespace uwb::interop
