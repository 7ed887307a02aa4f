// End to end over pseudo-terminals: uwb_sim emulates DWM1001 boards, the real uwb_bridge process
// speaks to them, and a test participant receives the ranges the world produced, within the
// firmware's quantisation: tiers-autocal rounds on START, pans-shell and pans-tlv tag streams.
// Then unplug/replug: devices vanish and return, and the bridge recovers each time.
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

#include "domains.hpp"
#include "process.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/writer.hpp"

namespace {
using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;
using uwb::test::eventually;
using Clock = std::chrono::steady_clock;

const std::map<uint16_t, Eigen::Vector3d> kAnchors = {
    {1, {0.0, 0.0, 0.3}}, {2, {7.0, 0.0, 0.3}}, {3, {7.5, 5.0, 0.3}}, {4, {-0.5, 6.0, 0.3}}};
const std::map<uint16_t, Eigen::Vector3d> kTags = {{0x1A01, {2.0, 3.0, 1.0}}, {0x1A02, {5.0, 2.0, 1.0}}};

std::string deployment(int domain, const uwb::test::TempDir& dir) {
  std::string s = "domain_id: " + std::to_string(domain) + "\nnetwork: brnet\nanchors:\n";
  for (const auto& [id, p] : kAnchors) s += "  - id: " + std::to_string(id) + "\n";
  s += "calibrator:\n  dimensions: 2\n  period_s: 0\n  round_timeout_s: 5\n";
  s += "devices:\n";
  s += "  - {port: " + dir.file("anchor1") + ", protocol: tiers-autocal, role: anchor, id: 1}\n";
  s += "  - {port: " + dir.file("tag1") + ", protocol: pans-shell, role: tag, id: 0x1A01}\n";
  s += "  - {port: " + dir.file("tag2") + ", protocol: pans-tlv, role: tag, id: 0x1A02}\n";
  s += "sim:\n  seed: 5\n  step_s: 0.5\n  steps: 0\n  ground_truth: " + dir.file("truth.csv") + "\n";
  s += "  anchors:\n";
  for (const auto& [id, p] : kAnchors)
    s += "    - {id: " + std::to_string(id) + ", position: [" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
         ", " + std::to_string(p.z()) + "], motion: static}\n";
  s += "  tags:\n";
  for (const auto& [id, p] : kTags)
    s += "    - {id: " + std::to_string(id) + ", position: [" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
         ", " + std::to_string(p.z()) + "], motion: static}\n";
  s += "  ranging:\n    anchors: {sigma: 0.0, quantum: 0.01}\n    tags: {sigma: 0.0, quantum: 0.001}\n";
  s += "  pans: {max_anchors: 4}\n";
  return s;
}

struct Harness {
  Harness(int domain, const uwb::test::TempDir& dir)
      : cfg(dir.write("deploy.yaml", deployment(domain, dir))),
        env{{"ROS_DOMAIN_ID", std::to_string(domain)}},
        participant([&] {
          uwb::dds::ParticipantOptions o;
          o.domain_id = domain;
          o.name = "bridge_e2e_test";
          return o;
        }()),
        commands(participant, uwb::dds::kCalibrationCommand),
        ranges(participant, uwb::dds::kRanges, [this](const msg::RangeArray& r) {
          std::lock_guard<std::mutex> l(mutex);
          if (r.round() != 0) rounds.push_back(r);
          for (const auto& x : r.ranges())
            if (x.kind() == msg::Range_Constants::KIND_ANCHOR_TAG) {
              tag_updates[x.initiator()].push_back(x);
              last_update[x.initiator()] = Clock::now();
            }
        }),
        sim("uwb_sim", {"--config", cfg, "--control", dir.file("control")}, dir.file("sim.log"), env),
        bridge("uwb_bridge", {"--config", cfg}, dir.file("bridge.log"), env) {}

  void start(uint32_t request) {
    msg::CalibrationCommand c;
    c.header(uwb::dds::make_header("brnet"));
    c.command(msg::CalibrationCommand_Constants::START);
    c.request_id(request);
    commands.publish(c);
  }
  size_t round_count() {
    std::lock_guard<std::mutex> l(mutex);
    return rounds.size();
  }
  size_t update_count(uint16_t tag) {
    std::lock_guard<std::mutex> l(mutex);
    return tag_updates[tag].size();
  }
  std::string logs() { return "--- sim\n" + sim.output() + "--- bridge\n" + bridge.output(); }

  std::string cfg;
  std::map<std::string, std::string> env;
  std::mutex mutex;
  std::vector<msg::RangeArray> rounds;
  std::map<uint16_t, std::vector<msg::Range>> tag_updates;
  std::map<uint16_t, Clock::time_point> last_update;
  uwb::dds::Participant participant;
  uwb::dds::Writer<msg::CalibrationCommandPubSubType> commands;
  uwb::dds::Reader<msg::RangeArrayPubSubType> ranges;
  uwb::test::Process sim;
  uwb::test::Process bridge;
};

double true_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm(); }

TEST(BridgeEndToEnd, EachProtocolDeliversTheWorldsRanges) {
  uwb::test::TempDir dir("bridge_e2e");
  Harness h(uwb::test::domain::kBridgeTiers, dir);
  ASSERT_TRUE(eventually([&] { return h.commands.matched_readers() > 0 && h.ranges.matched_writers() > 0; }, 10s))
      << h.logs();
  // pans-shell (shell entry, lec) and pans-tlv (dwm_loc_get polling) tag streams.
  ASSERT_TRUE(eventually([&] { return h.update_count(0x1A01) >= 20 && h.update_count(0x1A02) >= 20; }, 10s))
      << h.logs();
  // tiers-autocal: START -> `S` -> the N x N matrix -> one round.
  h.start(1);
  ASSERT_TRUE(eventually([&] { return h.round_count() >= 1; }, 5s)) << h.logs();

  std::lock_guard<std::mutex> l(h.mutex);
  const msg::RangeArray& round = h.rounds.front();
  EXPECT_NE(round.round(), 0u);
  EXPECT_EQ(round.header().frame_id(), "brnet");
  ASSERT_EQ(round.ranges().size(), 12u) << "4 anchors: 12 ordered pairs";
  for (const auto& r : round.ranges()) {
    EXPECT_EQ(r.kind(), msg::Range_Constants::KIND_ANCHOR_ANCHOR);
    const double truth = true_distance(kAnchors.at(r.initiator()), kAnchors.at(r.responder()));
    // The firmware truncates to whole centimetres.
    EXPECT_LE(r.distance(), truth + 1e-4) << r.initiator() << "->" << r.responder();
    EXPECT_GE(r.distance(), truth - 0.0101) << r.initiator() << "->" << r.responder();
    EXPECT_EQ(r.samples(), 5);
  }
  for (const auto& [tag, updates] : h.tag_updates) {
    ASSERT_TRUE(kTags.count(tag)) << "a tag update from unknown tag " << tag;
    for (const auto& r : updates) {
      const double truth = true_distance(kTags.at(tag), kAnchors.at(r.responder()));
      // pans-shell prints centimetres (two decimals); pans-tlv millimetres.
      EXPECT_NEAR(r.distance(), truth, tag == 0x1A01 ? 0.0101 : 0.0011) << "tag " << tag << " anchor " << r.responder();
    }
  }
}

bool send_control(const std::string& fifo, const std::string& line) {
  std::ofstream f(fifo);
  if (!f) return false;
  f << line << "\n";
  return static_cast<bool>(f);
}

TEST(BridgeEndToEnd, UnplugReplugFiftyTimes) {
  uwb::test::TempDir dir("bridge_replug");
  Harness h(uwb::test::domain::kBridgeReplug, dir);
  ASSERT_TRUE(eventually([&] { return h.update_count(0x1A01) >= 5 && h.commands.matched_readers() > 0; }, 10s))
      << h.logs();
  const double away_s = 0.2;
  std::vector<double> recovery_s;
  for (int i = 0; i < 50; ++i) {
    const auto sent = Clock::now();
    ASSERT_TRUE(send_control(dir.file("control"), "vanish tag1 " + std::to_string(away_s))) << h.logs();
    const auto back = sent + std::chrono::milliseconds(static_cast<int>(away_s * 1000));
    // A tag update that left the bridge after the device returned.
    ASSERT_TRUE(eventually(
        [&] {
          std::lock_guard<std::mutex> l(h.mutex);
          return h.last_update[0x1A01] > back;
        },
        3s))
        << "cycle " << i << "\n"
        << h.logs();
    std::lock_guard<std::mutex> l(h.mutex);
    recovery_s.push_back(std::chrono::duration<double>(h.last_update[0x1A01] - back).count());
  }
  double worst = 0;
  for (double r : recovery_s) worst = std::max(worst, r);
  std::printf("replug: worst time from the device's return to its next published update: %.3f s\n", worst);
  EXPECT_LT(worst, 1.0);

  // tiers-autocal: unplugged between rounds, every round requested while connected arrives.
  for (uint32_t k = 1; k <= 5; ++k) {
    ASSERT_TRUE(send_control(dir.file("control"), "vanish anchor1 0.2"));
    std::this_thread::sleep_for(1200ms);  // back, and reopened within a second
    const size_t before = h.round_count();
    h.start(k);
    ASSERT_TRUE(eventually([&] { return h.round_count() > before; }, 5s)) << "round " << k << "\n" << h.logs();
  }
  EXPECT_EQ(h.bridge.stop(), 0) << h.logs();
}

}  // namespace
