// End to end: the real uwb_calibrator process over loopback DDS. A round published by a test
// participant is answered with an AnchorMap matching the truth within 3 sigma of its own
// covariance; START gives MEASURING -> SOLVING -> DONE with the request's id; a START with no round
// fails with "no ranges within N s"; a degenerate round fails with a reason and publishes no map;
// a restarted calibrator republishes its map from the state file and its ids keep increasing.
#include <cmath>
#include <mutex>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

#include "calibrator_harness.hpp"
#include "domains.hpp"
#include "process.hpp"
#include "round_messages.hpp"
#include "uwb/dds/convert.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/writer.hpp"

namespace {
using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;
namespace st = msg::CalibrationStatus_Constants;
using uwb::test::eventually;

// Already in the paper's gauge: anchor 1 at the origin, 2 on +x, 3 at +y.
const std::vector<Eigen::Vector3d> kTruth = {{0, 0, 0}, {8, 0, 0}, {6, 7, 0}, {-1, 6, 0}, {3, 10, 0}};

std::string deployment(int domain, const std::string& extra = "") {
  return "domain_id: " + std::to_string(domain) +
         "\nnetwork: calnet\nanchors:\n  - id: 1\n  - id: 2\n  - id: 3\n  - id: 4\n  - id: 5\n"
         "calibrator:\n  dimensions: 2\n  period_s: 0\n" + extra;
}

// A round of the mean of 5 samples of `sigma` each per ordered pair.
msg::RangeArray round_of(const std::vector<Eigen::Vector3d>& truth, uint32_t round, double sigma, std::mt19937_64& rng) {
  return uwb::test::inter_anchor_round(truth, round, "calnet", sigma / std::sqrt(5.0), sigma, 5, rng);
}

std::map<std::string, std::string> env(int domain) { return {{"ROS_DOMAIN_ID", std::to_string(domain)}}; }

TEST(CalibratorEndToEnd, RoundGivesAMapWithinThreeSigma) {
  const int domain = uwb::test::domain::kCalibratorEndToEnd;
  uwb::test::TempDir dir("cal_e2e");
  uwb::test::CalibratorHarness h(domain, "calibrator_e2e_test", "calnet");
  uwb::test::Process cal("uwb_calibrator", {"--config", dir.write("d.yaml", deployment(domain))},
                         dir.file("cal.log"), env(domain));
  ASSERT_TRUE(eventually([&] { return h.connected(); }, 10s)) << cal.output();
  std::mt19937_64 rng(7);
  int outside = 0, coords = 0;
  const int rounds = 20;
  for (int k = 1; k <= rounds; ++k) {
    const size_t before = h.map_snapshot().size();
    ASSERT_TRUE(h.rounds.publish(round_of(kTruth, static_cast<uint32_t>(k), 0.05, rng)));
    ASSERT_TRUE(eventually([&] { return h.map_snapshot().size() > before; }, 5s)) << cal.output();
  }
  const auto maps = h.map_snapshot();
  uint32_t last_id = 0;
  for (const auto& m : maps) {
    EXPECT_GT(m.calibration_id(), last_id) << "calibration_id must strictly increase";
    last_id = m.calibration_id();
    EXPECT_EQ(m.request_id(), 0u) << "rounds published by anyone carry request_id 0";
    EXPECT_EQ(m.header().frame_id(), "calnet");
    ASSERT_EQ(m.anchors().size(), kTruth.size());
    for (size_t i = 0; i < kTruth.size(); ++i) {
      const auto& a = m.anchors()[i];
      EXPECT_EQ(a.id(), i + 1);
      const Eigen::Vector3d p = uwb::dds::to_vector(a.position());
      const Eigen::Matrix3d cov = uwb::dds::from_row_major(a.covariance());
      for (int c = 0; c < 2; ++c) {
        if (cov(c, c) == 0.0) {  // a coordinate the gauge fixes
          EXPECT_NEAR(p[c], kTruth[i][c], 1e-9);
          continue;
        }
        ++coords;
        if (std::abs(p[c] - kTruth[i][c]) > 3.0 * std::sqrt(cov(c, c))) ++outside;
      }
    }
  }
  EXPECT_EQ(maps.size(), static_cast<size_t>(rounds));
  EXPECT_LE(outside, 2) << "of " << coords << " coordinates outside 3 sigma";
  EXPECT_EQ(cal.stop(), 0) << cal.output();
}

TEST(CalibratorEndToEnd, StartMeasuresSolvesAndTimesOut) {
  const int domain = uwb::test::domain::kCalibratorStart;
  uwb::test::TempDir dir("cal_start");
  uwb::test::CalibratorHarness h(domain, "calibrator_e2e_test", "calnet");
  uwb::test::Process cal("uwb_calibrator",
                         {"--config", dir.write("d.yaml", deployment(domain, "  round_timeout_s: 1.0\n"))},
                         dir.file("cal.log"), env(domain));
  ASSERT_TRUE(eventually([&] { return h.connected() && h.commands.matched_readers() > 0; }, 10s)) << cal.output();

  // START with no round (and no bridge): FAILED "no ranges within 1 s" and that no bridge spoke.
  h.start(11);
  ASSERT_TRUE(eventually([&] { return h.has_status(11, st::FAILED); }, 5s)) << cal.output();
  EXPECT_TRUE(h.has_status(11, st::MEASURING));
  for (const auto& s : h.status_snapshot())
    if (s.request_id() == 11 && s.state() == st::FAILED) {
      EXPECT_EQ(s.message(), "no ranges within 1 s: no bridge has reported the origin anchor's device on "
                             "/diagnostics (is its uwb_bridge running?)");
    }

  // START, then the round: MEASURING -> SOLVING -> DONE and a map with request_id 12.
  h.start(12);
  ASSERT_TRUE(eventually([&] { return h.has_status(12, st::MEASURING); }, 5s));
  std::mt19937_64 rng(9);
  ASSERT_TRUE(h.rounds.publish(round_of(kTruth, 1, 0.05, rng)));
  ASSERT_TRUE(eventually([&] { return h.has_status(12, st::DONE); }, 5s)) << cal.output();
  EXPECT_TRUE(h.has_status(12, st::SOLVING));
  ASSERT_TRUE(eventually([&] { return !h.map_snapshot().empty(); }, 5s));
  EXPECT_EQ(h.map_snapshot().back().request_id(), 12u);

  // Unknown command code: FAILED with the reason, never a crash.
  msg::CalibrationCommand bad;
  bad.command(9);
  bad.request_id(13);
  h.commands.publish(bad);
  ASSERT_TRUE(eventually([&] { return h.has_status(13, st::FAILED); }, 5s)) << cal.output();

  // A collinear round: FAILED with a reason, and no new map.
  const size_t maps_before = h.map_snapshot().size();
  h.start(14);
  // As a bridge would: the round after the START was taken (the round reader takes samples on the
  // receive thread, the command reader on a worker, so an immediate round could overtake it).
  ASSERT_TRUE(eventually([&] { return h.has_status(14, st::MEASURING); }, 5s)) << cal.output();
  std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {2, 0, 0}, {4, 0, 0}, {6, 0, 0}, {8, 0, 0}};
  ASSERT_TRUE(h.rounds.publish(round_of(line, 2, 0.01, rng)));
  ASSERT_TRUE(eventually([&] { return h.has_status(14, st::FAILED); }, 5s)) << cal.output();
  std::string reason;
  for (const auto& s : h.status_snapshot())
    if (s.request_id() == 14 && s.state() == st::FAILED) reason = s.message();
  EXPECT_FALSE(reason.empty());
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(h.map_snapshot().size(), maps_before) << "a degenerate round must not give a map";
  EXPECT_EQ(cal.stop(), 0) << cal.output();
}

TEST(CalibratorEndToEnd, RestartRestoresTheMapAndIdsKeepIncreasing) {
  const int domain = uwb::test::domain::kCalibratorStateFile;
  uwb::test::TempDir dir("cal_state");
  const std::string cfg =
      dir.write("d.yaml", deployment(domain, "  state_file: " + dir.file("state/anchors.yaml") + "\n"));
  std::mt19937_64 rng(3);
  uint32_t first_id = 0;
  std::vector<double> first_x;
  {
    uwb::test::CalibratorHarness h(domain, "calibrator_e2e_test", "calnet");
    uwb::test::Process cal("uwb_calibrator", {"--config", cfg}, dir.file("cal1.log"), env(domain));
    ASSERT_TRUE(eventually([&] { return h.connected(); }, 10s)) << cal.output();
    for (uint32_t k = 1; k <= 3; ++k) {
      const size_t before = h.map_snapshot().size();
      ASSERT_TRUE(h.rounds.publish(round_of(kTruth, k, 0.05, rng)));
      ASSERT_TRUE(eventually([&] { return h.map_snapshot().size() > before; }, 5s)) << cal.output();
    }
    const msg::AnchorMap last = h.map_snapshot().back();
    first_id = last.calibration_id();
    for (const auto& a : last.anchors()) first_x.push_back(a.position().x());
    EXPECT_EQ(cal.stop(), 0);
  }
  // A new reader and a restarted calibrator: the map comes back (transient local) unchanged.
  uwb::test::CalibratorHarness h(domain, "calibrator_e2e_test", "calnet");
  uwb::test::Process cal("uwb_calibrator", {"--config", cfg}, dir.file("cal2.log"), env(domain));
  ASSERT_TRUE(eventually([&] { return !h.map_snapshot().empty(); }, 10s)) << cal.output();
  const auto restored = h.map_snapshot().front();
  EXPECT_EQ(restored.calibration_id(), first_id);
  ASSERT_EQ(restored.anchors().size(), first_x.size());
  for (size_t i = 0; i < first_x.size(); ++i) EXPECT_DOUBLE_EQ(restored.anchors()[i].position().x(), first_x[i]);
  ASSERT_TRUE(eventually([&] { return h.connected(); }, 10s));
  ASSERT_TRUE(h.rounds.publish(round_of(kTruth, 4, 0.05, rng)));
  ASSERT_TRUE(eventually([&] { return h.map_snapshot().size() >= 2; }, 5s)) << cal.output();
  EXPECT_EQ(h.map_snapshot().back().calibration_id(), first_id + 1);
  EXPECT_EQ(cal.stop(), 0);
}

TEST(CalibratorEndToEnd, BadConfigurationExitsWithOneLine) {
  uwb::test::TempDir dir("cal_bad");
  const auto [status, out] =
      uwb::test::run("uwb_calibrator", {"--config", dir.write("d.yaml", "anchors:\n  - id: 1\n  - id: 2\n")});
  EXPECT_EQ(status, 2);
  EXPECT_EQ(out, "uwb_calibrator: " + dir.file("d.yaml") + ": anchors: needs at least 3 anchors, got 2\n");
}

}  // namespace
