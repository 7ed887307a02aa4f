// Record a simulated deployment, play the bag into a fresh calibrator and localizer, and get the
// same maps and fixes as live. Real processes over loopback DDS:
// 1. live (domain 143): `uwb_ctl record live` while uwb_launch runs uwb_sim, the bridges,
//    uwb_calibrator and uwb_localizer for 7 s of simulated drift;
// 2. replay (domain 144): a fresh uwb_calibrator and uwb_localizer with the same deployment file,
//    `uwb_ctl record replay --topics /uwb/anchors /uwb/tags`, and `uwb_ctl play live --topics
//    /uwb/ranges --readers 2` (the bridges' rounds and tag updates only, once both the calibrator
//    and the localizer read them);
// 3. the two bags, read with uwb::bag: every live map again (same calibration_id and request_id),
//    equal to 1e-9 (positions, covariances, offsets, residual); every live fix again (same tag and
//    stamp) and, when it used the same map, equal to 1e-9.
// The one difference a replay cannot remove: a tag update that reaches the localizer within a
// millisecond or so of a new map may meet it in the other order than live, and then uses the
// other map. range_model.offset_sigma_m is 0 here (the simulated devices have no offsets), so the
// localizer fixes each update from its map and ranges alone and such an update changes that fix
// only; at most a few per map are allowed, and the count is recorded.
// A recorder records what is published after it matched the writer (as rosbag2's does): when
// discovery on a loaded machine is slow, the live bag lacks the first fixes (or maps) that the
// replay has, and when the simulation ends the live processes stop before the last ranges are
// used. Maps and fixes only the replay has are allowed before the first and after the last live one.
// A live bag without the first round (its recorder found the anchor bridge late) is recorded again.
#include <csignal>
#include <filesystem>
#include <map>
#include <sstream>
#include <thread>
#include <tuple>

#include <gtest/gtest.h>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "bag_test_util.hpp"
#include "domains.hpp"
#include "process.hpp"
#include "uwb/bag/bag_reader.hpp"
#include "uwb/dds/cdr.hpp"

namespace {
using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;

constexpr int kLive = uwb::test::domain::kBagRecordLive;
constexpr int kReplay = uwb::test::domain::kBagReplay;
constexpr double kTolerance = 1e-9;

std::string deployment(const std::string& dir) {
  std::ostringstream y;
  y << "domain_id: " << kLive << "\nnetwork: bagnet\n"
    << "anchors:\n  - {id: 1, height: 0.3}\n  - {id: 2, height: 0.3}\n  - {id: 3, height: 0.3}\n  - {id: 4, height: 0.3}\n"
    << "calibrator: {dimensions: 2, estimate_bias: false, period_s: 1.0}\n"
    << "localizer: {dimensions: 2, tag_height: 1.0}\n"
    << "range_model: {offset_sigma_m: 0.0}\n"
    << "devices:\n";
  for (int i = 1; i <= 4; ++i)
    y << "  - {port: " << dir << "/anchor" << i << ", protocol: tiers-autocal, role: anchor, id: " << i << "}\n";
  y << "  - {port: " << dir << "/tag1, protocol: pans-shell, role: tag, id: 0x1A01}\n"
    << "  - {port: " << dir << "/tag2, protocol: pans-tlv, role: tag, id: 0x1A02}\n"
    << "sim:\n  seed: 11\n  step_s: 0.5\n  steps: 14\n  area: {min: [-5.0, -5.0, 0.0], max: [20.0, 12.0, 2.0]}\n"
    << "  anchors:\n"
    << "    - {id: 1, position: [0.0, 0.0, 0.3], motion: {model: paper, velocity: [0.08, 0.02, 0.0], noise: 0.03, max_step: 0.1}}\n"
    << "    - {id: 2, position: [8.0, 0.0, 0.3], motion: {model: paper, velocity: [0.10, -0.02, 0.0], noise: 0.03, max_step: 0.1}}\n"
    << "    - {id: 3, position: [8.0, 6.0, 0.3], motion: {model: paper, velocity: [0.06, 0.04, 0.0], noise: 0.03, max_step: 0.1}}\n"
    << "    - {id: 4, position: [0.0, 6.0, 0.3], motion: {model: paper, velocity: [0.08, 0.00, 0.0], noise: 0.03, max_step: 0.1}}\n"
    << "  tags:\n    - {id: 0x1A01, position: [2.5, 2.0, 1.0], motion: {model: in_hull, noise: 0.01}}\n"
    << "    - {id: 0x1A02, position: [5.5, 4.0, 1.0], motion: {model: in_hull, noise: 0.01}}\n"
    << "  ranging:\n"
    << "    anchors: {sigma: 0.035, sigma_per_m: 0.001, quantum: 0.01, nlos_probability: 0.02, nlos_min: 0.3, nlos_max: 2.0}\n"
    << "    tags: {sigma: 0.04, sigma_per_m: 0.001, quantum: 0.001, nlos_probability: 0.02, nlos_min: 0.3, nlos_max: 2.0}\n"
    << "  pans: {max_anchors: 4, anchor_positions: initial}\n";
  return y.str();
}

template <typename PubSubType>
std::vector<typename PubSubType::type> messages_of(const std::string& bag, const std::string& topic) {
  uwb::bag::BagReader reader(bag);
  reader.check_counts();
  std::vector<typename PubSubType::type> out;
  const auto index = reader.find_topic(topic);
  if (!index) return out;
  reader.select({*index});
  uwb::bag::BagMessage m;
  while (reader.next(m)) {
    out.emplace_back();
    EXPECT_TRUE(uwb::dds::from_cdr<PubSubType>(m.data, out.back())) << bag << " " << topic;
  }
  return out;
}

template <typename A>
double max_difference(const A& a, const A& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

double difference(const msg::Anchor& a, const msg::Anchor& b) {
  const auto& p = a.position();
  const auto& q = b.position();
  return std::max({std::abs(p.x() - q.x()), std::abs(p.y() - q.y()), std::abs(p.z() - q.z()),
                   max_difference(a.covariance(), b.covariance()), std::abs(a.range_offset() - b.range_offset()),
                   std::abs(a.range_offset_variance() - b.range_offset_variance())});
}

struct MapComparison {
  double largest = 0;   // difference of any field (positions, covariances, offsets, residual)
  int same = 0;         // live maps found again
  int replay_only = 0;  // before the first or after the last live one (see the file's comment)
};

MapComparison compare_maps(const std::vector<msg::AnchorMap>& live, const std::vector<msg::AnchorMap>& replay) {
  MapComparison c;
  std::map<uint32_t, const msg::AnchorMap*> by_id;
  for (const auto& m : replay) by_id[m.calibration_id()] = &m;
  for (const auto& m : live) {
    const auto it = by_id.find(m.calibration_id());
    EXPECT_NE(it, by_id.end()) << "live map " << m.calibration_id() << " was not made again";
    if (it == by_id.end()) continue;
    const msg::AnchorMap& r = *it->second;
    EXPECT_EQ(r.request_id(), m.request_id());
    c.largest = std::max(c.largest, static_cast<double>(std::abs(r.residual_rms() - m.residual_rms())));
    EXPECT_EQ(r.anchors().size(), m.anchors().size());
    for (std::size_t i = 0; i < std::min(m.anchors().size(), r.anchors().size()); ++i) {
      EXPECT_EQ(r.anchors()[i].id(), m.anchors()[i].id());
      c.largest = std::max(c.largest, difference(r.anchors()[i], m.anchors()[i]));
    }
    ++c.same;
  }
  for (const auto& m : replay)
    if (std::none_of(live.begin(), live.end(), [&](const auto& l) { return l.calibration_id() == m.calibration_id(); })) {
      EXPECT_TRUE(live.empty() || m.calibration_id() < live.front().calibration_id() ||
                  m.calibration_id() > live.back().calibration_id())
          << "replayed map " << m.calibration_id() << " between live ones";
      ++c.replay_only;
    }
  EXPECT_LE(c.largest, kTolerance);
  return c;
}

using FixKey = std::tuple<uint16_t, int32_t, uint32_t>;  // tag, stamp
std::map<FixKey, msg::TagFix> by_key(const std::vector<msg::TagFix>& fixes) {
  std::map<FixKey, msg::TagFix> m;
  for (const auto& f : fixes) m[{f.tag(), f.header().stamp().sec(), f.header().stamp().nanosec()}] = f;
  return m;
}

struct FixComparison {
  double largest = 0;     // difference of position or covariance over the fixes of the same map
  int same = 0;           // same map, equal to 1e-9
  int other_map = 0;      // the update met the new map in the other order
  int replay_only = 0;    // before the first or after the last live fix of the tag (see the file's comment)
};

FixComparison compare_fixes(const std::vector<msg::TagFix>& live_v, const std::vector<msg::TagFix>& replay_v) {
  const auto live = by_key(live_v), replay = by_key(replay_v);
  FixComparison c;
  std::map<uint16_t, FixKey> first_live, last_live;
  for (const auto& [key, f] : live) {
    if (!first_live.count(f.tag())) first_live[f.tag()] = key;
    last_live[f.tag()] = std::max(last_live[f.tag()], key);
    const auto it = replay.find(key);
    EXPECT_NE(it, replay.end()) << "no replayed fix for tag " << f.tag() << " at " << std::get<1>(key) << "."
                                << std::get<2>(key);
    if (it == replay.end()) continue;
    if (it->second.calibration_id() != f.calibration_id()) {
      ++c.other_map;
      continue;
    }
    const auto& p = f.position();
    const auto& q = it->second.position();
    const double d = std::max({std::abs(p.x() - q.x()), std::abs(p.y() - q.y()), std::abs(p.z() - q.z()),
                               max_difference(f.covariance(), it->second.covariance())});
    EXPECT_LE(d, kTolerance) << "tag " << f.tag();
    c.largest = std::max(c.largest, d);
    EXPECT_EQ(it->second.anchors_used(), f.anchors_used());
    ++c.same;
  }
  for (const auto& [key, f] : replay)
    if (!live.count(key)) {
      EXPECT_TRUE(!first_live.count(f.tag()) || key < first_live[f.tag()] || key > last_live[f.tag()])
          << "replayed fix of tag " << f.tag() << " at " << std::get<1>(key) << "." << std::get<2>(key)
          << " between live ones";
      ++c.replay_only;
    }
  return c;
}

std::string text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

bool wait_for_text(uwb::test::Process& p, const std::string& text, std::chrono::milliseconds timeout) {
  return uwb::test::eventually([&] { return p.output().find(text) != std::string::npos; }, timeout);
}

// 1. Live, recorded: `uwb_ctl record` from before uwb_launch starts until after it ended.
void record_live(const uwb::test::TempDir& dir, const std::string& yaml, const std::string& bag) {
  uwb::test::Process rec("uwb_ctl", {"--domain", std::to_string(kLive), "record", bag}, dir.file("rec.log"));
  ASSERT_TRUE(wait_for_text(rec, "recording 6 topics", 10s)) << rec.output();
  uwb::test::Process launch("uwb_launch", {yaml, "--quiet"}, dir.file("launch.log"),
                            {{"ROS_DOMAIN_ID", std::to_string(kLive)}});
  const auto launched = launch.wait(60s);
  ASSERT_TRUE(launched.has_value()) << launch.output();
  ASSERT_EQ(*launched, 0) << launch.output();
  std::this_thread::sleep_for(300ms);
  rec.signal(SIGINT);
  ASSERT_EQ(rec.wait(10s).value_or(-1), 0) << rec.output();
}

// Whether the live bag holds every round the live calibrator solved, from the bridge's first on:
// a recorder that found the anchor bridge only after its first round (discovery can take one
// announcement period, 3 s) lacks it, and then the replay's chain of maps starts elsewhere.
bool has_every_round(const std::string& bag) {
  const auto rounds = messages_of<msg::RangeArrayPubSubType>(bag, "/uwb/ranges");
  const auto maps = messages_of<msg::AnchorMapPubSubType>(bag, "/uwb/anchors");
  uint32_t expected = 1;
  for (const auto& r : rounds)
    if (r.round() != 0 && r.round() != expected++) return false;
  return expected > 1 && !maps.empty() && maps.back().calibration_id() < expected;
}

// 2. The live bag's ranges played into a fresh calibrator and localizer, their output recorded.
void replay(const uwb::test::TempDir& dir, const std::string& yaml, const std::string& live, const std::string& bag) {
  const std::map<std::string, std::string> env{{"ROS_DOMAIN_ID", std::to_string(kReplay)}};
  uwb::test::Process cal("uwb_calibrator", {"--config", yaml}, dir.file("cal.log"), env);
  uwb::test::Process loc("uwb_localizer", {"--config", yaml}, dir.file("loc.log"), env);
  uwb::test::Process rec("uwb_ctl", {"--domain", std::to_string(kReplay), "record", bag, "--topics", "/uwb/anchors",
                                     "/uwb/tags"}, dir.file("rec2.log"));
  ASSERT_TRUE(wait_for_text(cal, "running on domain", 10s)) << cal.output();
  ASSERT_TRUE(wait_for_text(loc, "running on domain", 10s)) << loc.output();
  ASSERT_TRUE(wait_for_text(rec, "recording 2 topics", 10s)) << rec.output();
  const auto [played, out] =
      uwb::test::run("uwb_ctl", {"--domain", std::to_string(kReplay), "play", live, "--topics", "/uwb/ranges",
                                 "--readers", "2", "--wait", "10"}, 60s);  // the calibrator and the localizer
  ASSERT_EQ(played, 0) << out;
  std::this_thread::sleep_for(500ms);
  rec.signal(SIGINT);
  ASSERT_EQ(rec.wait(10s).value_or(-1), 0) << rec.output();
  EXPECT_EQ(cal.stop(), 0) << cal.output();
  EXPECT_EQ(loc.stop(), 0) << loc.output();
}

// 4. recalibrate: the live bag's rounds offline give the live maps (to the printed millimetre).
// False when they could not be compared: the live bag lacks a round or a map (a recorder that
// matched late), so the chains of maps differ.
bool expect_recalibrated_live_maps(const std::string& yaml, const std::string& live,
                                   const std::vector<msg::AnchorMap>& maps) {
  const auto [status, out] = uwb::test::run("uwb_ctl", {"recalibrate", live, "--config", yaml}, 30s);
  EXPECT_EQ(status, 0) << out;
  const auto printed = uwb::test::printed_maps(out);
  if (printed.size() != maps.size() || maps.front().calibration_id() != 1) return false;
  for (std::size_t k = 0; k < printed.size(); ++k) {
    EXPECT_EQ(printed[k].size(), maps[k].anchors().size()) << out;
    for (std::size_t i = 0; i < std::min(printed[k].size(), maps[k].anchors().size()); ++i) {
      const auto& a = maps[k].anchors()[i];
      EXPECT_EQ(printed[k][i][0], a.id());
      EXPECT_NEAR(printed[k][i][1], a.position().x(), 5.1e-4) << "map " << k + 1 << "\n" << out;
      EXPECT_NEAR(printed[k][i][2], a.position().y(), 5.1e-4) << "map " << k + 1 << "\n" << out;
    }
  }
  return true;
}

TEST(BagRecordPlay, ReplayGivesTheLiveMapsAndFixes) {
  uwb::test::TempDir dir("bag_record_play");
  const std::string yaml = dir.write("deploy.yaml", deployment(dir.path()));
  const std::string live_bag = dir.file("live"), replay_bag = dir.file("replay");
  ASSERT_NO_FATAL_FAILURE(record_live(dir, yaml, live_bag));
  if (!has_every_round(live_bag)) {  // once more, rarely: see has_every_round
    RecordProperty("live_recorded_again", 1);
    std::filesystem::remove_all(live_bag);
    ASSERT_NO_FATAL_FAILURE(record_live(dir, yaml, live_bag));
    ASSERT_TRUE(has_every_round(live_bag)) << "the live recorder missed a round twice";
  }
  ASSERT_NO_FATAL_FAILURE(replay(dir, yaml, live_bag, replay_bag));

  // 3. The same maps and fixes.
  const auto live_maps = messages_of<msg::AnchorMapPubSubType>(live_bag, "/uwb/anchors");
  const auto replay_maps = messages_of<msg::AnchorMapPubSubType>(replay_bag, "/uwb/anchors");
  ASSERT_GE(live_maps.size(), 2u);  // the second seeded by the first
  const MapComparison maps = compare_maps(live_maps, replay_maps);
  const auto live_fixes = messages_of<msg::TagFixPubSubType>(live_bag, "/uwb/tags");
  const auto replay_fixes = messages_of<msg::TagFixPubSubType>(replay_bag, "/uwb/tags");
  ASSERT_GE(live_fixes.size(), 50u);
  const FixComparison c = compare_fixes(live_fixes, replay_fixes);
  EXPECT_LE(c.other_map, 3 * static_cast<int>(live_maps.size()));
  RecordProperty("maps_same", maps.same);
  RecordProperty("maps_replay_only", maps.replay_only);
  RecordProperty("map_difference", text(maps.largest));
  RecordProperty("fix_difference", text(c.largest));
  RecordProperty("fixes_live", static_cast<int>(live_fixes.size()));
  RecordProperty("fixes_same", c.same);
  RecordProperty("fixes_other_map", c.other_map);
  RecordProperty("fixes_replay_only", c.replay_only);
  std::printf("live maps %zu: %d made again (largest difference %g), %d replayed only; live fixes %zu: %d of the "
              "same map (largest difference %g), %d met the new map in the other order, %d replayed only\n",
              live_maps.size(), maps.same, maps.largest, maps.replay_only, live_fixes.size(), c.same, c.largest,
              c.other_map, c.replay_only);
  RecordProperty("recalibrate_compared", expect_recalibrated_live_maps(yaml, live_bag, live_maps) ? 1 : 0);
}

}  // namespace
