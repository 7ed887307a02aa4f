// Issue #21, with the real processes: a START that waits for its device, and deployments that never
// share device paths.
// - OriginUnplugged: uwb_sim, uwb_bridge and uwb_calibrator; the origin anchor's device vanishes
//   just before a START. Back 2 s later: the round completes (DONE, the bridge held the START).
//   Gone for longer than the round timeout: `uwb_ctl calibrate` FAILED naming the device.
// - TwoDemosSideBySide: one deployment file ($run_dir ports) under two uwb_launch at once on two
//   domains: both calibrate, no "in use" in any log.
// - DemosOneAfterAnother: five launches in a row, each calibrated by `uwb_ctl calibrate` 0.2 s
//   after it started: five DONE.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>

#include "domains.hpp"
#include "process.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/writer.hpp"

namespace {
using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace msg = uwb_msgs::msg;
using uwb::test::eventually;

// Four static anchors of the paper's layout; `ports` is "$run_dir" or a folder.
std::string deployment(int domain, const std::string& ports, double round_timeout_s, int steps) {
  std::ostringstream y;
  y << "domain_id: " << domain << "\nnetwork: iso\n"
    << "anchors:\n  - {id: 1, height: 0.3}\n  - {id: 2, height: 0.3}\n  - {id: 3, height: 0.3}\n"
    << "  - {id: 4, height: 0.3}\n"
    << "calibrator: {dimensions: 2, measurements_per_pair: 3, estimate_bias: false, period_s: 0, round_timeout_s: "
    << round_timeout_s << "}\n"
    << "devices:\n";
  for (int i = 1; i <= 4; ++i)
    y << "  - {port: " << ports << "/anchor" << i << ", protocol: tiers-autocal, role: anchor, id: " << i
      << ", range_offset: -0.3574}\n";
  y << "sim:\n  seed: 3\n  step_s: 0.5\n  steps: " << steps << "\n  anchors:\n"
    << "    - {id: 1, position: [0, 0, 0.3]}\n    - {id: 2, position: [8, 0, 0.3]}\n"
    << "    - {id: 3, position: [8, 6, 0.3]}\n    - {id: 4, position: [0, 6, 0.3]}\n"
    << "  ranging:\n    anchors: {sigma: 0.03, offset: 0.3574}\n";
  return y.str();
}

std::map<std::string, std::string> domain_env(int domain) { return {{"ROS_DOMAIN_ID", std::to_string(domain)}}; }

void send_fault(const std::string& fifo, const std::string& line) {
  std::ofstream out(fifo);
  out << line << "\n";
}

std::pair<int, std::string> calibrate(const std::string& file, int domain) {
  return uwb::test::run("uwb_ctl", {"--config", file, "--domain", std::to_string(domain), "calibrate", "--timeout",
                                    "25"},
                        40s);
}

// A client that sends START and follows its request's status.
struct StartClient {
  explicit StartClient(int domain)
      : participant([&] {
          uwb::dds::ParticipantOptions o;
          o.domain_id = domain;
          o.name = "start_client";
          return o;
        }()),
        commands(participant, uwb::dds::kCalibrationCommand),
        statuses(participant, uwb::dds::kCalibrationStatusLog, [this](const msg::CalibrationStatus& s) {
          std::lock_guard<std::mutex> l(mutex);
          last[s.request_id()] = s.state();
        }) {}

  void start(uint32_t request) {
    msg::CalibrationCommand c;
    c.header(uwb::dds::make_header("iso"));
    c.command(msg::CalibrationCommand_Constants::START);
    c.request_id(request);
    commands.publish(c);
  }
  int state_of(uint32_t request) {
    std::lock_guard<std::mutex> l(mutex);
    const auto it = last.find(request);
    return it == last.end() ? -1 : it->second;
  }

  uwb::dds::Participant participant;
  std::mutex mutex;
  std::map<uint32_t, int> last;
  uwb::dds::Writer<msg::CalibrationCommandPubSubType> commands;
  uwb::dds::Reader<msg::CalibrationStatusPubSubType> statuses;
};

TEST(LaunchIsolation, OriginUnpluggedJustBeforeStart) {
  const int domain = uwb::test::domain::kOriginUnplugged;
  uwb::test::TempDir dir("origin_unplug");
  const std::string file = dir.write("d.yaml", deployment(domain, dir.path(), 5.0, 0));
  const std::string fifo = dir.file("control");
  uwb::test::Process sim("uwb_sim", {"--config", file, "--control", fifo}, dir.file("sim.log"), domain_env(domain));
  ASSERT_TRUE(eventually([&] { return sim.output().find("uwb_sim: ready") != std::string::npos; }, 15s)) << sim.output();
  uwb::test::Process bridge("uwb_bridge", {"--config", file}, dir.file("bridge.log"), domain_env(domain));
  uwb::test::Process cal("uwb_calibrator", {"--config", file}, dir.file("cal.log"), domain_env(domain));

  auto [status, out] = calibrate(file, domain);  // the first: everything connected
  ASSERT_EQ(status, 0) << out << bridge.output() << cal.output();

  // Unplugged, START at once (from a writer already matched: uwb_ctl's own start-up can outlast
  // 2 s on a loaded machine), replugged 2 s later: the held START gives the round.
  const std::string origin = dir.file("anchor1");
  StartClient client(domain);
  ASSERT_TRUE(eventually([&] { return client.commands.matched_readers() >= 2; }, 10s));  // bridge, calibrator
  send_fault(fifo, "vanish " + origin + " 2");
  ASSERT_TRUE(eventually([&] { return bridge.output().find(origin + ": missing") != std::string::npos; }, 5s))
      << bridge.output();
  client.start(4242);
  EXPECT_TRUE(eventually([&] { return client.state_of(4242) == msg::CalibrationStatus_Constants::DONE; }, 15s))
      << bridge.output() << cal.output();
  EXPECT_NE(bridge.output().find("request 4242: held: " + origin + " is not connected"), std::string::npos)
      << bridge.output();

  ASSERT_TRUE(eventually([&] { return bridge.output().rfind(origin + ": idle") > bridge.output().rfind("missing"); },
                         10s)) << bridge.output();
  send_fault(fifo, "vanish " + origin + " 12");
  ASSERT_TRUE(eventually([&] {
    const std::string o = bridge.output();
    return o.rfind(origin + ": missing") != std::string::npos && o.rfind(origin + ": missing") > o.rfind("idle");
  }, 5s)) << bridge.output();
  std::tie(status, out) = calibrate(file, domain);
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("calibration FAILED: no ranges within 5 s: the origin anchor's bridge reports its device " +
                     origin + " not connected"),
            std::string::npos)
      << out << cal.output();
  EXPECT_EQ(cal.stop(), 0) << cal.output();
  EXPECT_EQ(bridge.stop(), 0) << bridge.output();
}

// The run folder uwb_launch printed ("logs in /tmp/uwb_launch_<pid>/logs").
std::string run_folder(const std::string& launch_out) {
  const std::string lead = "logs in ";
  const size_t at = launch_out.find(lead);
  if (at == std::string::npos) return "";
  const size_t end = launch_out.find("/logs", at + lead.size());
  return end == std::string::npos ? "" : launch_out.substr(at + lead.size(), end - at - lead.size());
}

// Every log of a finished launch; none may say a port was in use.
void expect_no_port_fights(const std::string& folder) {
  ASSERT_FALSE(folder.empty());
  std::error_code ec;
  int logs = 0;
  for (const auto& e : fs::directory_iterator(folder + "/logs", ec)) {
    ++logs;
    std::ifstream in(e.path());
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str().find("in use"), std::string::npos) << e.path() << ":\n" << text.str();
  }
  EXPECT_GE(logs, 6) << folder << ": sim, four bridges, calibrator, localizer";
  fs::remove_all(folder, ec);
}

TEST(LaunchIsolation, TwoDemosSideBySide) {
  const int a = uwb::test::domain::kSideBySideA, b = uwb::test::domain::kSideBySideB;
  uwb::test::TempDir dir("side_by_side");
  const std::string file = dir.write("d.yaml", deployment(a, "$run_dir", 10.0, 40));
  uwb::test::Process first("uwb_launch", {file, "--quiet"}, dir.file("a.log"), domain_env(a));
  uwb::test::Process second("uwb_launch", {file, "--quiet"}, dir.file("b.log"), domain_env(b));
  std::this_thread::sleep_for(200ms);
  std::pair<int, std::string> got_a, got_b;
  std::thread ta([&] { got_a = calibrate(file, a); });
  std::thread tb([&] { got_b = calibrate(file, b); });
  ta.join();
  tb.join();
  EXPECT_EQ(got_a.first, 0) << got_a.second << first.output();
  EXPECT_EQ(got_b.first, 0) << got_b.second << second.output();
  EXPECT_EQ(first.stop(10s), 0) << first.output();
  EXPECT_EQ(second.stop(10s), 0) << second.output();
  EXPECT_NE(run_folder(first.output()), run_folder(second.output()));
  expect_no_port_fights(run_folder(first.output()));
  expect_no_port_fights(run_folder(second.output()));
}

TEST(LaunchIsolation, DemosOneAfterAnother) {
  const int domain = uwb::test::domain::kOneAfterAnother;
  uwb::test::TempDir dir("one_after_another");
  const std::string file = dir.write("d.yaml", deployment(domain, "$run_dir", 10.0, 40));
  for (int i = 0; i < 5; ++i) {
    uwb::test::Process launch("uwb_launch", {file, "--quiet"}, dir.file("launch" + std::to_string(i) + ".log"),
                              domain_env(domain));
    std::this_thread::sleep_for(200ms);
    const auto [status, out] = calibrate(file, domain);
    EXPECT_EQ(status, 0) << "launch " << i << ":\n" << out << launch.output();
    EXPECT_EQ(launch.stop(10s), 0) << launch.output();
    expect_no_port_fights(run_folder(launch.output()));
  }
}

}  // namespace
