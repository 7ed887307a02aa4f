// uwb_ctl play and recalibrate on bags that are not whole or not ours, and recalibrate's maps.
// - A bag cut at a random byte, one whose message is cut short, one with a foreign type (the real
//   TIERS bag: sensor_msgs/Range), a topic it does not have: exit 2 and one line naming the bag
//   and, where it is about one, the topic. Nothing is published: these are refused before DDS.
// - recalibrate: the rounds of a bag, solved with the deployment's settings, print the maps the
//   calibration library gives for them (each seeding the next), skip tag ranges and a repeated round.
#include <algorithm>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

#include "bag_test_util.hpp"
#include "process.hpp"
#include "round_messages.hpp"
#include "uwb/bag/bag_writer.hpp"
#include "uwb/calibration/calibrator.hpp"
#include "uwb/calibrator_node/calibrator_node.hpp"
#include "uwb/calibrator_node/round_pairs.hpp"
#include "uwb/config/deployment.hpp"
#include "uwb/dds/cdr.hpp"

namespace {
namespace fs = std::filesystem;
namespace msg = uwb_msgs::msg;
using namespace std::chrono_literals;

const std::vector<Eigen::Vector3d> kTruth = {{0, 0, 0}, {8, 0, 0}, {7, 6, 0}, {-1, 5, 0}};

// A bag of `n` rounds of kTruth on /uwb/ranges, a round-0 message of tag ranges after the first,
// and round 2 again at the end (a repeated round).
std::vector<msg::RangeArray> write_rounds_bag(const fs::path& bag, int n) {
  std::mt19937_64 rng(3);
  std::vector<msg::RangeArray> rounds;
  uwb::bag::BagWriter w(bag);
  const int64_t topic = w.add_topic({"/uwb/ranges", "uwb_msgs/msg/RangeArray", "cdr", ""});
  int64_t t = 1'700'000'000'000'000'000;
  for (int k = 1; k <= n; ++k) {
    rounds.push_back(uwb::test::inter_anchor_round(kTruth, static_cast<uint32_t>(k), "ctlnet", 0.03, 0.03, 5, rng));
    rounds.back().header().stamp().sec(1'700'000'000 + k);
    rounds.back().header().stamp().nanosec(0);
    w.write(topic, t += 1'000'000'000, uwb::dds::to_cdr<msg::RangeArrayPubSubType>(rounds.back()));
    if (k == 1) {
      msg::RangeArray tags = rounds.back();
      tags.round(0);
      for (auto& r : tags.ranges()) r.kind(msg::Range_Constants::KIND_ANCHOR_TAG);
      w.write(topic, t += 1'000'000, uwb::dds::to_cdr<msg::RangeArrayPubSubType>(tags));
    }
  }
  if (n >= 2) w.write(topic, t += 1'000'000'000, uwb::dds::to_cdr<msg::RangeArrayPubSubType>(rounds[1]));
  return rounds;
}

std::string deployment() {
  return "domain_id: 0\nnetwork: ctlnet\nanchors:\n  - id: 1\n  - id: 2\n  - id: 3\n  - id: 4\n"
         "calibrator:\n  dimensions: 2\n  period_s: 0\n";
}

void expect_one_line_exit_2(const std::pair<int, std::string>& result, const std::string& expected_start) {
  const auto& [status, out] = result;
  EXPECT_EQ(status, 2) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_EQ(out.rfind(expected_start, 0), 0u) << out;
}

TEST(BagCtl, DamagedOrForeignBagsExitTwoWithOneLine) {
  uwb::test::TempDir dir("bagctl");
  write_rounds_bag(dir.file("whole"), 30);
  const uintmax_t size = fs::file_size(dir.file("whole/whole_0.db3"));
  std::mt19937 rng(9);
  for (int i = 0; i < 4; ++i) {
    const std::string bag = dir.file("cut" + std::to_string(i));
    fs::copy(dir.file("whole"), bag);
    fs::resize_file(bag + "/whole_0.db3", rng() % size);
    const std::string name = "uwb_ctl: cut" + std::to_string(i) + ": whole_0.db3: ";
    expect_one_line_exit_2(uwb::test::run("uwb_ctl", {"play", bag}, 20s), name);
    const std::string config = dir.write("d.yaml", deployment());
    expect_one_line_exit_2(uwb::test::run("uwb_ctl", {"recalibrate", bag, "--config", config}, 20s), name);
  }
  expect_one_line_exit_2(uwb::test::run("uwb_ctl", {"play", std::string(UWB_REAL_DATA_DIR) + "/rosbag2_tiers_test1"}, 20s),
                         "uwb_ctl: rosbag2_tiers_test1: topic /uwb/tof/n_1/n_2/distance has type sensor_msgs/msg/Range, "
                         "which uwb_ctl cannot play");
  expect_one_line_exit_2(uwb::test::run("uwb_ctl", {"play", dir.file("whole"), "--topics", "/uwb/nope"}, 20s),
                         "uwb_ctl: whole: no topic /uwb/nope (it has /uwb/ranges)");
  expect_one_line_exit_2(uwb::test::run("uwb_ctl", {"play", dir.file("nothing")}, 20s), "uwb_ctl: ");
  // A whole file whose message is cut short: the message's CDR is checked before anything goes out.
  {
    uwb::bag::BagWriter w(dir.file("short"));
    const auto round = write_rounds_bag(dir.file("tmp"), 1).front();
    std::vector<uint8_t> cdr = uwb::dds::to_cdr<msg::RangeArrayPubSubType>(round);
    cdr.resize(cdr.size() - 9);
    w.write(w.add_topic({"/uwb/ranges", "uwb_msgs/msg/RangeArray", "cdr", ""}), 5, cdr);
  }
  expect_one_line_exit_2(uwb::test::run("uwb_ctl", {"play", dir.file("short")}, 20s),
                         "uwb_ctl: short: topic /uwb/ranges: message 1 (");
  expect_one_line_exit_2(uwb::test::run("uwb_ctl", {"recalibrate", dir.file("whole")}, 20s),
                         "uwb_ctl: recalibrate: --config FILE is needed");
}

TEST(BagCtl, RecalibratePrintsTheLibrarysMaps) {
  uwb::test::TempDir dir("bagctl");
  const auto rounds = write_rounds_bag(dir.file("rounds"), 4);
  const std::string config = dir.write("d.yaml", deployment());
  const auto [status, out] = uwb::test::run("uwb_ctl", {"recalibrate", dir.file("rounds"), "--config", config}, 30s);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("round 2 (+4.001 s, 12 ranges): dropped: stamped 1700000002.000, not after the last round taken"),
            std::string::npos) << out;
  EXPECT_NE(out.find("rounds: 5 rounds, 4 maps, 0 not solved, 1 dropped; residual rms mean "), std::string::npos) << out;

  const uwb::config::Deployment d = uwb::config::load_deployment(config);
  uwb::calibration::Calibrator solver(uwb::calibrator_node::calibration_options(d));
  const auto specs = uwb::calibrator_node::anchor_specs(d);
  const auto maps = uwb::test::printed_maps(out);
  ASSERT_EQ(maps.size(), rounds.size()) << out;
  std::vector<uwb::calibration::AnchorPosition> previous;
  for (std::size_t k = 0; k < rounds.size(); ++k) {
    const auto result = solver.calibrate(specs, uwb::calibrator_node::round_pairs(rounds[k]),
                                         previous.empty() ? nullptr : &previous);
    ASSERT_TRUE(result.ok) << result.reason;
    previous = result.positions();
    ASSERT_EQ(maps[k].size(), result.anchors.size()) << out;
    for (std::size_t i = 0; i < result.anchors.size(); ++i) {
      EXPECT_EQ(maps[k][i][0], result.anchors[i].id);
      EXPECT_NEAR(maps[k][i][1], result.anchors[i].position.x(), 5.1e-4) << "map " << k + 1 << " anchor " << i;
      EXPECT_NEAR(maps[k][i][2], result.anchors[i].position.y(), 5.1e-4) << "map " << k + 1 << " anchor " << i;
    }
    const std::string residual = "residual rms " + [&] {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3f", result.residual_rms_m);
      return std::string(buf);
    }() + " m";
    EXPECT_NE(out.find(": map " + std::to_string(k + 1) + " (request 0), " + residual), std::string::npos) << out;
  }
}

}  // namespace
