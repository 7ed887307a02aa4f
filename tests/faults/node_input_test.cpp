// Bad input over DDS to the real uwb_calibrator and uwb_localizer processes. A test participant
// publishes rounds, tag ranges, maps and commands with every kind of mistake: ranges that are NaN,
// infinite, negative, zero, beyond 1 km, from unknown anchor ids, self-ranges, duplicated, out of
// order in time or repeated; maps with non-finite or repeated anchors; unknown command codes.
// Each must give a counted drop (the node's summary line) or a FAILED status with the reason, the
// map and the fixes that are published must stay right, and nothing may crash.
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "calibrator_harness.hpp"
#include "domains.hpp"
#include "process.hpp"
#include "round_messages.hpp"
#include "summary_line.hpp"
#include "uwb/dds/convert.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/writer.hpp"

namespace {
using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;
namespace st = msg::CalibrationStatus_Constants;
using uwb::test::eventually;
using uwb::test::last_count;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
const char* const kNet = "faultnet";

std::map<std::string, std::string> env(int domain) { return {{"ROS_DOMAIN_ID", std::to_string(domain)}}; }

uwb::dds::ParticipantOptions test_participant(int domain) {
  uwb::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "faults_node_input_test";
  return o;
}

msg::Range range(uint8_t kind, uint16_t from, uint16_t to, float distance, const builtin_interfaces::msg::Time& stamp) {
  msg::Range r;
  r.stamp(stamp);
  r.initiator(from);
  r.responder(to);
  r.kind(kind);
  r.distance(distance);
  r.stddev(0.02f);
  r.samples(5);
  return r;
}

// ---- calibrator -------------------------------------------------------------------------------

// The paper's gauge already: anchor 1 at the origin, 2 on +x, 3 at +y.
const std::vector<Eigen::Vector3d> kAnchors2d = {{0, 0, 0}, {8, 0, 0}, {6, 7, 0}, {-1, 6, 0}, {3, 10, 0}};

std::string calibrator_yaml(int domain) {
  return "domain_id: " + std::to_string(domain) + "\nnetwork: " + kNet +
         "\nanchors:\n  - id: 1\n  - id: 2\n  - id: 3\n  - id: 4\n  - id: 5\n"
         "calibrator:\n  dimensions: 2\n  period_s: 0\n  round_timeout_s: 30\n";
}

void expect_map_near_truth(const msg::AnchorMap& m, double tolerance) {
  ASSERT_EQ(m.anchors().size(), kAnchors2d.size());
  for (size_t i = 0; i < kAnchors2d.size(); ++i) {
    const Eigen::Vector3d p = uwb::dds::to_vector(m.anchors()[i].position());
    EXPECT_EQ(m.anchors()[i].id(), i + 1);
    EXPECT_NEAR(p.x(), kAnchors2d[i].x(), tolerance) << "anchor " << i + 1;
    EXPECT_NEAR(p.y(), kAnchors2d[i].y(), tolerance) << "anchor " << i + 1;
  }
}

TEST(CalibratorBadInput, BadRangesAreDroppedAndCountedStaleRoundsGiveNoMap) {
  const int domain = uwb::test::domain::kFaultsCalibratorInput;
  uwb::test::TempDir dir("faults_cal_input");
  uwb::test::CalibratorHarness h(domain, "faults_node_input_test", kNet);
  uwb::test::Process cal("uwb_calibrator", {"--config", dir.write("d.yaml", calibrator_yaml(domain))},
                         dir.file("cal.log"), env(domain));
  ASSERT_TRUE(eventually([&] { return h.connected(); }, 15s)) << cal.output();
  std::mt19937_64 rng(170);
  constexpr uint8_t AA = msg::Range_Constants::KIND_ANCHOR_ANCHOR;

  // 1. A good round with every kind of bad range mixed in: the map is still right, and DONE says
  //    what was dropped.
  msg::RangeArray r1 = uwb::test::inter_anchor_round(kAnchors2d, 1, kNet, 0.01, 0.02, 5, rng);
  const auto t1 = r1.header().stamp();
  for (const auto& bad : {range(AA, 1, 2, kNaN, t1), range(AA, 1, 3, -4.0f, t1), range(AA, 1, 4, 0.0f, t1),
                          range(AA, 2, 3, 2000.0f, t1), range(AA, 2, 4, kInf, t1), range(AA, 1, 99, 5.0f, t1),
                          range(AA, 3, 3, 5.0f, t1)})
    r1.ranges().push_back(bad);
  const msg::Range first = r1.ranges().front();
  r1.ranges().push_back(first);  // a duplicated good range: used, it is a measurement
  size_t statuses_before = h.status_count();
  ASSERT_TRUE(h.rounds.publish(r1));
  ASSERT_TRUE(eventually([&] { return h.map_count() == 1; }, 10s)) << cal.output();
  expect_map_near_truth(h.last_map(), 0.1);
  ASSERT_TRUE(eventually([&] { return h.status_after(statuses_before, 0, st::DONE).has_value(); }, 5s));
  const std::string done = h.status_after(statuses_before, 0, st::DONE)->message();
  EXPECT_NE(done.find("dropped 5 invalid"), std::string::npos) << done;
  EXPECT_NE(done.find("1 ranges with unknown anchor ids"), std::string::npos) << done;
  EXPECT_NE(done.find("1 self-ranges"), std::string::npos) << done;

  // 2. A round of nothing but bad ranges: FAILED with the reason, and no map.
  msg::RangeArray r2;
  r2.header(uwb::dds::make_header(kNet));
  r2.round(2);
  const auto t2 = r2.header().stamp();
  for (const auto& bad : {range(AA, 1, 2, kNaN, t2), range(AA, 1, 3, -1.0f, t2), range(AA, 2, 3, 5000.0f, t2),
                          range(AA, 1, 99, 4.0f, t2)})
    r2.ranges().push_back(bad);
  statuses_before = h.status_count();
  ASSERT_TRUE(h.rounds.publish(r2));
  ASSERT_TRUE(eventually([&] { return h.status_after(statuses_before, 0, st::FAILED).has_value(); }, 10s))
      << cal.output();
  const std::string failed = h.status_after(statuses_before, 0, st::FAILED)->message();
  EXPECT_NE(failed.find("no usable ranges"), std::string::npos) << failed;
  EXPECT_NE(failed.find("3 invalid"), std::string::npos) << failed;

  // 3. A round stamped before the last one (out of order), then round 1 again (repeated): both
  //    dropped. A fresh round after them gives exactly one more map (one writer: in order).
  msg::RangeArray old = uwb::test::inter_anchor_round(kAnchors2d, 3, kNet, 0.01, 0.02, 5, rng);
  auto stamp = t2;
  stamp.sec(stamp.sec() - 10);
  old.header().stamp(stamp);
  for (auto& r : old.ranges()) r.stamp(stamp);
  statuses_before = h.status_count();
  ASSERT_TRUE(h.rounds.publish(old));
  ASSERT_TRUE(h.rounds.publish(r1));
  ASSERT_TRUE(h.rounds.publish(uwb::test::inter_anchor_round(kAnchors2d, 4, kNet, 0.01, 0.02, 5, rng)));
  ASSERT_TRUE(eventually([&] { return h.map_count() == 2; }, 10s)) << cal.output();
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(h.map_count(), 2u) << "a stale or repeated round gave a map";
  expect_map_near_truth(h.last_map(), 0.1);
  EXPECT_EQ(h.last_map().calibration_id(), 2u);
  {
    std::lock_guard<std::mutex> l(h.mutex);
    int solving = 0;
    for (size_t i = statuses_before; i < h.status_log.size(); ++i) solving += h.status_log[i].state() == st::SOLVING;
    EXPECT_EQ(solving, 1) << "only the fresh round is solved";
  }

  EXPECT_EQ(cal.stop(), 0) << cal.output();
  const std::string log = cal.output();
  EXPECT_EQ(last_count(log, "dropped: ranges"), 7 + 4) << log;
  EXPECT_EQ(last_count(log, "stale rounds"), 2) << log;
  EXPECT_EQ(last_count(log, "maps"), 2) << log;
}

TEST(CalibratorBadInput, UnknownCommandCodesFailWithTheReason) {
  const int domain = uwb::test::domain::kFaultsCalibratorCommands;
  uwb::test::TempDir dir("faults_cal_commands");
  uwb::test::CalibratorHarness h(domain, "faults_node_input_test", kNet);
  uwb::test::Process cal("uwb_calibrator", {"--config", dir.write("d.yaml", calibrator_yaml(domain))},
                         dir.file("cal.log"), env(domain));
  ASSERT_TRUE(eventually([&] { return h.connected(); }, 15s)) << cal.output();

  for (uint8_t code : {2, 9, 255}) {
    const uint32_t request = 20u + code;
    h.command(code, request);
    ASSERT_TRUE(eventually([&] { return h.status_after(0, request, st::FAILED).has_value(); }, 5s)) << cal.output();
    EXPECT_EQ(h.status_after(0, request, st::FAILED)->message(),
              "unknown command code " + std::to_string(code) + " (expected START=0 or ABORT=1)");
  }
  // ABORT with nothing running, START with the largest measurements_per_pair, then ABORT.
  h.command(msg::CalibrationCommand_Constants::ABORT, 30);
  h.command(msg::CalibrationCommand_Constants::START, 31, 65535);
  ASSERT_TRUE(eventually([&] { return h.status_after(0, 31, st::MEASURING).has_value(); }, 5s)) << cal.output();
  h.command(msg::CalibrationCommand_Constants::ABORT, 32);
  ASSERT_TRUE(eventually([&] { return h.status_after(0, 31, st::IDLE).has_value(); }, 5s)) << cal.output();
  EXPECT_EQ(h.status_after(0, 31, st::IDLE)->message(), "aborted by request 32");
  EXPECT_EQ(h.map_count(), 0u) << "no command here may give a map";

  // Still serving: a round gives a map.
  std::mt19937_64 rng(174);
  ASSERT_TRUE(h.rounds.publish(uwb::test::inter_anchor_round(kAnchors2d, 1, kNet, 0.01, 0.02, 5, rng)));
  ASSERT_TRUE(eventually([&] { return h.map_count() == 1; }, 10s)) << cal.output();
  expect_map_near_truth(h.last_map(), 0.1);
  EXPECT_EQ(cal.stop(), 0) << cal.output();
  EXPECT_EQ(last_count(cal.output(), "unknown commands"), 3) << cal.output();
}

// ---- localizer --------------------------------------------------------------------------------

const std::vector<Eigen::Vector3d> kAnchors3d = {{0, 0, 0}, {10, 0, 0.5}, {10, 8, 2.5}, {0, 8, 1.0}, {5, 4, 3.0}};
const Eigen::Vector3d kTag(4.0, 3.0, 1.2);
constexpr double kTagSigma = 0.02;

msg::AnchorMap anchor_map(uint32_t calibration_id) {
  msg::AnchorMap m;
  m.header(uwb::dds::make_header(kNet));
  m.calibration_id(calibration_id);
  for (size_t i = 0; i < kAnchors3d.size(); ++i) {
    msg::Anchor a;
    a.id(static_cast<uint16_t>(i + 1));
    a.position(uwb::dds::to_point(kAnchors3d[i]));
    a.covariance(uwb::dds::to_row_major(Eigen::Matrix3d::Identity() * 1e-6));
    m.anchors().push_back(a);
  }
  return m;
}

struct TagUpdate {
  msg::RangeArray ra;
  // Good ranges to anchors `ids` (1-based; noise of SD `sigma`), then `extra` as given.
  TagUpdate(uint16_t tag, const std::vector<int>& ids, std::mt19937_64& rng,
            std::optional<builtin_interfaces::msg::Time> at = std::nullopt, double sigma = kTagSigma) {
    std::normal_distribution<double> noise(0.0, sigma);
    ra.header(uwb::dds::make_header(kNet));
    if (at) ra.header().stamp(*at);
    ra.round(0);
    for (int id : ids) {
      const double d = (kTag - kAnchors3d[static_cast<size_t>(id - 1)]).norm() + noise(rng);
      add(tag, static_cast<uint16_t>(id), static_cast<float>(d));
    }
  }
  TagUpdate& add(uint16_t tag, uint16_t anchor, float distance) {
    msg::Range r = range(msg::Range_Constants::KIND_ANCHOR_TAG, tag, anchor, distance, ra.header().stamp());
    r.stddev(static_cast<float>(kTagSigma));
    r.samples(1);
    ra.ranges().push_back(r);
    return *this;
  }
};

TEST(LocalizerBadInput, BadRangesStaleUpdatesAndBadMapsAreDroppedAndCounted) {
  const int domain = uwb::test::domain::kFaultsLocalizerInput;
  uwb::test::TempDir dir("faults_loc_input");
  const std::string cfg = dir.write("d.yaml", "domain_id: " + std::to_string(domain) + "\nnetwork: " + kNet +
                                                  "\nanchors:\n  - id: 1\n  - id: 2\n  - id: 3\n  - id: 4\n"
                                                  "  - id: 5\nlocalizer:\n  dimensions: 3\n");
  uwb::dds::Participant participant(test_participant(domain));
  uwb::dds::Writer<msg::AnchorMapPubSubType> maps(participant, uwb::dds::kAnchors);
  uwb::dds::Writer<msg::RangeArrayPubSubType> ranges(participant, uwb::dds::kRanges);
  ASSERT_TRUE(maps.publish(anchor_map(7)));  // transient local: the localizer gets it on start
  std::mutex mutex;
  std::map<uint16_t, std::vector<msg::TagFix>> fixes;
  uwb::dds::Reader<msg::TagFixPubSubType> fix_reader(participant, uwb::dds::kTags, [&](const msg::TagFix& f) {
    std::lock_guard<std::mutex> l(mutex);
    fixes[f.tag()].push_back(f);
  });
  auto fixes_of = [&](uint16_t tag) {
    std::lock_guard<std::mutex> l(mutex);
    return fixes[tag];
  };
  uwb::test::Process loc("uwb_localizer", {"--config", cfg}, dir.file("loc.log"), env(domain));
  ASSERT_TRUE(eventually([&] { return ranges.matched_readers() > 0 && fix_reader.matched_writers() > 0; }, 15s))
      << loc.output();
  // The warm-up's ranges are exact and draw from a generator of their own: how many of them are
  // fixed depends on timing, and the localizer learns the anchors' offsets from every fix, so
  // noisy ones would move the checked fixes below by a different amount every run.
  std::mt19937_64 warm_up_rng(170), rng(171);
  ASSERT_TRUE(eventually(
      [&] {
        ranges.publish(TagUpdate(0x0100, {1, 2, 3, 4, 5}, warm_up_rng, std::nullopt, 0.0).ra);
        std::this_thread::sleep_for(50ms);
        return !fixes_of(0x0100).empty();
      },
      15s))
      << loc.output();

  // One tag per case: four good ranges and one bad one to anchor 5; five good and one to an
  // anchor the map does not have; five good and a second, wrong range to anchor 2.
  const std::vector<std::pair<uint16_t, float>> bad5 = {
      {0x0101, kNaN}, {0x0102, -3.0f}, {0x0103, 0.0f}, {0x0104, 2000.0f}, {0x0105, kInf}};
  for (const auto& [tag, d] : bad5) ASSERT_TRUE(ranges.publish(TagUpdate(tag, {1, 2, 3, 4}, rng).add(tag, 5, d).ra));
  ASSERT_TRUE(ranges.publish(TagUpdate(0x0106, {1, 2, 3, 4, 5}, rng).add(0x0106, 99, 4.0f).ra));
  const float wrong = static_cast<float>((kTag - kAnchors3d[1]).norm() + 4.0);
  ASSERT_TRUE(ranges.publish(TagUpdate(0x0107, {1, 2, 3, 4, 5}, rng).add(0x0107, 2, wrong).ra));
  // Two good ranges, the rest bad: no fix.
  ASSERT_TRUE(ranges.publish(
      TagUpdate(0x0108, {1, 2}, rng).add(0x0108, 3, kNaN).add(0x0108, 4, -1.0f).add(0x0108, 99, 3.0f).ra));
  // Out of order and repeated: T (fix), T - 1 s (dropped), T again (dropped), T + 0.1 s (fix).
  const auto t = uwb::dds::make_header(kNet).stamp();
  auto earlier = t, later = t;
  earlier.sec(t.sec() - 1);
  later.sec(t.sec() + (t.nanosec() >= 900000000u ? 1 : 0));
  later.nanosec((t.nanosec() + 100000000u) % 1000000000u);
  const msg::RangeArray at_t = TagUpdate(0x0109, {1, 2, 3, 4, 5}, rng, t).ra;
  const msg::RangeArray at_earlier = TagUpdate(0x0109, {1, 2, 3, 4, 5}, rng, earlier).ra;
  const msg::RangeArray at_later = TagUpdate(0x0109, {1, 2, 3, 4, 5}, rng, later).ra;
  for (const msg::RangeArray* update : {&at_t, &at_earlier, &at_t, &at_later}) ASSERT_TRUE(ranges.publish(*update));
  // Two different updates with one stamp (a bridge stamps the lines of one read() alike): both fixed.
  for (int k = 0; k < 2; ++k) ASSERT_TRUE(ranges.publish(TagUpdate(0x010A, {1, 2, 3, 4, 5}, rng, t).ra));
  // The end of the sequence (one writer: delivered in order).
  ASSERT_TRUE(eventually(
      [&] {
        ranges.publish(TagUpdate(0x01FF, {1, 2, 3, 4, 5}, rng).ra);
        std::this_thread::sleep_for(50ms);
        return !fixes_of(0x01FF).empty();
      },
      10s))
      << loc.output();

  for (const auto& [tag, d] : bad5) {
    const auto f = fixes_of(tag);
    ASSERT_EQ(f.size(), 1u) << "tag " << tag;
    EXPECT_EQ(f[0].anchors_used(), 4) << "tag " << tag << ": the bad range must be left out";
    // 4 ranges in 3-D determine the fix exactly, with the tag's range offset from its prior
    // (range_model): one noisy draw lands a few decimetres off; a bad range kept would be metres.
    EXPECT_LT((uwb::dds::to_vector(f[0].position()) - kTag).norm(), 0.5) << "tag " << tag;
  }
  for (uint16_t tag : {uint16_t{0x0106}, uint16_t{0x0107}}) {
    const auto f = fixes_of(tag);
    ASSERT_EQ(f.size(), 1u) << "tag " << tag;
    EXPECT_EQ(f[0].anchors_used(), 5) << "tag " << tag;
    EXPECT_LT((uwb::dds::to_vector(f[0].position()) - kTag).norm(), 0.3) << "tag " << tag;
  }
  EXPECT_TRUE(fixes_of(0x0108).empty()) << "two usable anchors gave a fix";
  EXPECT_EQ(fixes_of(0x010A).size(), 2u) << "a second update with the same stamp but other ranges was dropped";
  const auto stale = fixes_of(0x0109);
  ASSERT_EQ(stale.size(), 2u) << "an out-of-order or repeated update gave a fix";
  EXPECT_EQ(uwb::dds::to_seconds(stale[0].header().stamp()), uwb::dds::to_seconds(t));
  EXPECT_EQ(uwb::dds::to_seconds(stale[1].header().stamp()), uwb::dds::to_seconds(later));

  // Bad maps: refused, the fixes keep using map 7. Then a good map 11 is taken.
  msg::AnchorMap nan_map = anchor_map(8);
  nan_map.anchors()[2].position().y(std::numeric_limits<double>::quiet_NaN());
  msg::AnchorMap twice = anchor_map(9);
  twice.anchors()[4].id(2);
  msg::AnchorMap empty = anchor_map(10);
  empty.anchors().clear();
  // One at a time: /uwb/anchors keeps the last map only, a newer one replaces one not yet taken.
  for (const auto& m : {nan_map, twice, empty}) {
    ASSERT_TRUE(maps.publish(m));
    const std::string refused = "anchor map " + std::to_string(m.calibration_id()) + " refused";
    ASSERT_TRUE(eventually([&] { return loc.output().find(refused) != std::string::npos; }, 10s)) << loc.output();
  }
  ASSERT_TRUE(eventually(
      [&] {
        ranges.publish(TagUpdate(0x010A, {1, 2, 3, 4, 5}, rng).ra);
        std::this_thread::sleep_for(50ms);
        return !fixes_of(0x010A).empty();
      },
      10s));
  for (const auto& f : fixes_of(0x010A)) {
    EXPECT_EQ(f.calibration_id(), 7u) << "a refused map was used";
    EXPECT_LT((uwb::dds::to_vector(f.position()) - kTag).norm(), 0.3);
  }
  ASSERT_TRUE(maps.publish(anchor_map(11)));
  ASSERT_TRUE(eventually(
      [&] {
        ranges.publish(TagUpdate(0x010B, {1, 2, 3, 4, 5}, rng).ra);
        std::this_thread::sleep_for(50ms);
        const auto f = fixes_of(0x010B);
        return !f.empty() && f.back().calibration_id() == 11u;
      },
      10s))
      << loc.output();

  EXPECT_EQ(loc.stop(), 0) << loc.output();
  const std::string log = loc.output();
  EXPECT_EQ(last_count(log, "invalid ranges"), 5 + 2) << log;
  EXPECT_EQ(last_count(log, "duplicate ranges"), 1) << log;
  EXPECT_EQ(last_count(log, "stale updates"), 2) << log;
  EXPECT_EQ(last_count(log, "bad maps"), 3) << log;
  EXPECT_EQ(last_count(log, "unknown-anchor ranges"), 2) << log;
  EXPECT_NE(log.find("anchor map 8 refused: anchor 3 has a non-finite position"), std::string::npos) << log;
  EXPECT_NE(log.find("anchor map 9 refused: anchor 2 appears twice"), std::string::npos) << log;
}

}  // namespace
