// uwb_ctl against the real uwb_calibrator process. The test plays the bridge: for a request it
// publishes a round of noisy inter-anchor ranges of a known layout. `uwb_ctl calibrate` exits 0
// and prints the map matching the layout; with no round it exits 1 with the calibrator's reason;
// `echo anchors|status --count 1` print one line and exit 0; a bad topic is refused with exit 2.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

#include "domains.hpp"
#include "process.hpp"
#include "round_messages.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/writer.hpp"

namespace {
using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;
using uwb::test::eventually;

constexpr int kDomain = uwb::test::domain::kCtl;
// In the paper's gauge already: 1 at the origin, 2 on +x, 3 at +y.
const std::vector<Eigen::Vector3d> kTruth = {{0, 0, 0}, {8, 0, 0}, {7, 6, 0}, {-1, 5, 0}};
constexpr double kSigma = 0.03;

std::string deployment() {
  return "domain_id: " + std::to_string(kDomain) +
         "\nnetwork: ctlnet\nanchors:\n  - id: 1\n  - id: 2\n  - id: 3\n  - id: 4\n"
         "calibrator:\n  dimensions: 2\n  period_s: 0\n  round_timeout_s: 1.0\n";
}

// Plays the bridge: answers the first `rounds_left` requests with a round, each when the
// calibrator reports it MEASURING. (A real bridge answers the START itself; this one does not
// report on /diagnostics, so uwb_ctl does not wait for it to match, and a freshly started
// uwb_ctl's START could reach the calibrator and never this reader. The calibrator's status
// writer was matched long before.)
struct FakeBridge {
  FakeBridge()
      : participant([] {
          uwb::dds::ParticipantOptions o;
          o.domain_id = kDomain;
          o.name = "fake_bridge";
          return o;
        }()),
        ranges(participant, uwb::dds::kRanges),
        statuses(participant, uwb::dds::kCalibrationStatusLog, [this](const msg::CalibrationStatus& s) {
          if (s.state() != msg::CalibrationStatus_Constants::MEASURING || s.request_id() == 0) return;
          if (!answered.insert(s.request_id()).second || rounds_left.load() <= 0) return;
          --rounds_left;
          ranges.publish(round());
        }) {}

  msg::RangeArray round() { return uwb::test::inter_anchor_round(kTruth, ++round_no, "ctlnet", kSigma, kSigma, 5, rng); }

  std::mt19937_64 rng{11};
  uint32_t round_no = 0;
  std::atomic<int> rounds_left{0};
  std::set<uint32_t> answered;  // request ids (the status reader's thread only)
  uwb::dds::Participant participant;
  uwb::dds::Writer<msg::RangeArrayPubSubType> ranges;
  uwb::dds::Reader<msg::CalibrationStatusPubSubType> statuses;
};

// Rows "id x y z sx sy sz" of the printed map table.
std::vector<std::vector<double>> map_rows(const std::string& out) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::vector<double> v;
    for (double x; ls >> x;) v.push_back(x);
    if (v.size() == 7 && ls.eof()) rows.push_back(v);
  }
  return rows;
}

TEST(Ctl, CalibrateEchoAndFailure) {
  uwb::test::TempDir dir("ctl");
  const std::string file = dir.write("d.yaml", deployment());
  FakeBridge bridge;
  uwb::test::Process cal("uwb_calibrator", {"--config", file}, dir.file("cal.log"),
                         {{"ROS_DOMAIN_ID", std::to_string(kDomain)}});
  ASSERT_TRUE(eventually([&] { return bridge.ranges.matched_readers() > 0; }, 10s)) << cal.output();

  // DONE: exit 0 and the map.
  bridge.rounds_left = 1;
  auto [status, out] = uwb::test::run("uwb_ctl", {"--config", file, "calibrate", "--timeout", "10"}, 20s);
  ASSERT_EQ(status, 0) << out << cal.output();
  EXPECT_NE(out.find("DONE"), std::string::npos) << out;
  const auto rows = map_rows(out);
  ASSERT_EQ(rows.size(), kTruth.size()) << out;
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][0], static_cast<double>(i + 1)) << out;
    // 12 ranges of 3 cm for 5 free coordinates: each well within 0.15 m (> 5 sigma of the fit).
    EXPECT_NEAR(rows[i][1], kTruth[i].x(), 0.15) << out;
    EXPECT_NEAR(rows[i][2], kTruth[i].y(), 0.15) << out;
  }
  EXPECT_EQ(rows[0][1], 0.0);
  EXPECT_EQ(rows[1][2], 0.0);
  // The DONE message follows the table (4 anchors cannot determine a range bias: it says so).
  EXPECT_NE(out.find("\nnotes: estimate_bias ignored: the network cannot determine a range bias"), std::string::npos)
      << out;

  // echo: the latched map and the last status, one line each.
  std::tie(status, out) = uwb::test::run("uwb_ctl", {"--domain", std::to_string(kDomain), "echo", "anchors",
                                                     "--count", "1", "--timeout", "10"}, 20s);
  EXPECT_EQ(status, 0) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_NE(out.find("map 1 "), std::string::npos) << out;
  std::tie(status, out) = uwb::test::run("uwb_ctl", {"--config", file, "echo", "status", "--count", "1",
                                                     "--timeout", "10"}, 20s);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("DONE"), std::string::npos) << out;

  // echo ranges: the next round, published while it listens.
  uwb::test::Process echo("uwb_ctl", {"--config", file, "echo", "ranges", "--count", "1", "--timeout", "10"},
                          dir.file("echo.log"));
  // Discovery: the calibrator and uwb_ctl both read /uwb/ranges.
  ASSERT_TRUE(eventually([&] { return bridge.ranges.matched_readers() >= 2; }, 10s)) << echo.output();
  std::this_thread::sleep_for(200ms);  // the reader's side of the match
  bridge.ranges.publish(bridge.round());
  const auto echo_status = echo.wait(15s);
  ASSERT_TRUE(echo_status.has_value()) << echo.output();
  EXPECT_EQ(*echo_status, 0) << echo.output();
  EXPECT_NE(echo.output().find("round 2 n 12: 1->2 "), std::string::npos) << echo.output();

  // No round: the calibrator's FAILED reason, exit 1.
  bridge.rounds_left = 0;
  std::tie(status, out) = uwb::test::run("uwb_ctl", {"--config", file, "calibrate", "--timeout", "10"}, 20s);
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("calibration FAILED: no ranges within 1 s"), std::string::npos) << out;

  // Bad use: exit 2 (CLI) and a one-line reason.
  std::tie(status, out) = uwb::test::run("uwb_ctl", {"--config", file, "echo", "nonsense"}, 20s);
  EXPECT_NE(status, 0) << out;
  std::tie(status, out) = uwb::test::run("uwb_ctl", {"--config", dir.file("missing.yaml"), "echo", "tags"}, 20s);
  EXPECT_EQ(status, 2) << out;
  EXPECT_EQ(cal.stop(), 0) << cal.output();
}

TEST(Ctl, CalibrateWithoutACalibratorTimesOut) {
  const auto [status, out] =
      uwb::test::run("uwb_ctl", {"--domain", std::to_string(kDomain + 50), "calibrate", "--timeout", "2"}, 20s);
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("no calibrator on domain 192"), std::string::npos) << out;
}

}  // namespace
