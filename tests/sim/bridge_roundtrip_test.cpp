// What the emulator writes, read back by the bridge's parsers (uwb::bridge, read-only here):
// the contract's formats on both sides agree, and injected wire faults are dropped, not misread.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include <unistd.h>

#include <gtest/gtest.h>

#include "recording_sink.hpp"
#include "serial_client.hpp"
#include "uwb/bridge/pans_shell_parser.hpp"
#include "uwb/bridge/pans_tlv_parser.hpp"
#include "uwb/bridge/tiers_parser.hpp"
#include "uwb/sim/emulator.hpp"
#include "uwb/sim/pans_device.hpp"
#include "uwb/sim/tiers_device.hpp"
#include "uwb/sim/tiers_format.hpp"

namespace uwb::sim {
namespace {

namespace fs = std::filesystem;
using testing::RecordingSink;

WorldConfig noisy_world(uint64_t seed) {
  WorldConfig c;
  c.seed = seed;
  c.area.min = Eigen::Vector3d(-5, -5, 0);
  c.area.max = Eigen::Vector3d(15, 15, 3);
  const Eigen::Vector3d p[5] = {{0, 0, 0.3}, {7.9, 0.2, 0.3}, {8.1, 6.0, 0.3}, {0.1, 5.9, 0.3}, {4, 9, 1.5}};
  for (int i = 0; i < 5; ++i) {
    EntityConfig a;
    a.id = static_cast<uint16_t>(10 + i);
    a.position = p[i];
    c.anchors.push_back(a);
  }
  EntityConfig t;
  t.id = 0xBEEF;
  t.position = Eigen::Vector3d(3, 3, 1);
  c.tags.push_back(t);
  c.anchor_ranging.sigma = 0.05;
  c.anchor_ranging.offset = 0.3574;
  c.anchor_ranging.nlos_probability = 0.1;
  c.anchor_ranging.dropout_probability = 0.15;
  c.tag_ranging.sigma = 0.05;
  c.tag_ranging.dropout_probability = 0.1;
  return c;
}

std::vector<uwb::bridge::TiersRound> feed_in_chunks(uwb::bridge::TiersParser& p, const std::string& s) {
  std::vector<uwb::bridge::TiersRound> out;
  for (std::size_t i = 0; i < s.size(); i += 7) {  // any chunking must give the same rounds
    const std::string chunk = s.substr(i, 7);
    auto r = p.feed(reinterpret_cast<const uint8_t*>(chunk.data()), chunk.size());
    out.insert(out.end(), r.begin(), r.end());
  }
  return out;
}

TEST(BridgeRoundTrip, TiersRoundsParseToTheWorldsRound) {
  World w(noisy_world(21));
  RecordingSink out;
  TiersTiming timing;
  timing.measurements_per_pair = 8;
  TiersDevice dev(out, w, true, timing);
  uwb::bridge::TiersParser parser(5);
  TimePoint t{};
  dev.boot(t);
  int missing = 0;
  for (int round = 0; round < 20; ++round) {
    w.step();
    // The device samples the round when 'S' arrives; a twin world with the same seed gives the
    // same round to compare against.
    World twin(noisy_world(21));
    for (uint64_t s = 0; s < w.step_count(); ++s) twin.step();
    for (int k = 0; k < round; ++k) twin.anchor_round(timing.measurements_per_pair);
    const RangingRound expect = twin.anchor_round(timing.measurements_per_pair);
    dev.receive("S", t);
    t += from_seconds(timing.round_seconds(5));
    dev.tick(t);
    const auto rounds = feed_in_chunks(parser, out.take());
    ASSERT_EQ(rounds.size(), 1u) << "round " << round;
    const auto& got = rounds[0];
    ASSERT_EQ(got.n, 5u);
    for (std::size_t i = 0; i < 5; ++i) {
      for (std::size_t j = 0; j < 5; ++j) {
        const auto& cell = got.at(i, j);
        const PairStats& p = expect.at(i, j);
        if (i == j || !p.valid) {
          EXPECT_FALSE(cell.has_value()) << i << "," << j;
          missing += i != j;
          continue;
        }
        ASSERT_TRUE(cell.has_value()) << i << "," << j;
        EXPECT_EQ(cell->distance_cm, tiers_centimetres(p.mean));
        ASSERT_TRUE(cell->sd_cm.has_value());
        EXPECT_EQ(*cell->sd_cm, tiers_centimetres(p.sd));
      }
    }
  }
  EXPECT_GT(missing, 0);  // dropouts made it through as 255,255
  EXPECT_EQ(parser.stats().frames_ok, 20u);
  EXPECT_EQ(parser.stats().frames_dropped, 0u);
}

TEST(BridgeRoundTrip, LecLinesParseToTheAnchorsAndDistances) {
  World w(noisy_world(5));
  RecordingSink out;
  PansSettings s;
  s.max_anchors = 0;  // all five
  PansDevice dev(out, w, config::Role::Tag, 0xBEEF, 0, s, w.anchor_positions());
  TimePoint t{};
  dev.boot(t);
  dev.receive("\r\r", t);
  dev.receive("lec\r", t);
  for (int k = 0; k < 50; ++k) {
    t += from_seconds(0.1);
    dev.tick(t);
  }
  uwb::bridge::PansShellParser parser;
  const std::string bytes = out.take();
  const auto events = parser.feed(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  int updates = 0, prompts = 0;
  for (const auto& e : events) {
    if (e.kind == uwb::bridge::ShellEvent::Kind::Prompt) ++prompts;
    if (e.kind != uwb::bridge::ShellEvent::Kind::TagUpdate) continue;
    ++updates;
    ASSERT_GE(e.update.anchors.size(), 1u);
    for (const auto& a : e.update.anchors) {
      const int idx = w.anchor_index(a.anchor_id);
      ASSERT_GE(idx, 0) << a.anchor_id;
      EXPECT_NEAR(a.x, w.anchor_position(static_cast<std::size_t>(idx)).x(), 0.005);
      EXPECT_NEAR(a.distance_m, w.true_tag_distance(0, static_cast<std::size_t>(idx)), 0.3);  // 6 sigma
    }
  }
  EXPECT_EQ(updates, 50);
  EXPECT_EQ(prompts, 2);
  EXPECT_EQ(parser.stats().lines_dropped, 0u);
}

TEST(BridgeRoundTrip, TlvRepliesParse) {
  World w(noisy_world(8));
  RecordingSink out;
  PansDevice dev(out, w, config::Role::Tag, 0xBEEF, 0, PansSettings{}, w.anchor_positions());
  dev.boot(TimePoint{});
  uwb::bridge::PansTlvParser parser;
  const auto req = uwb::bridge::encode_loc_get();
  for (int k = 0; k < 30; ++k) {
    dev.receive(std::string(reinterpret_cast<const char*>(req.data()), req.size()), TimePoint{});
    const std::string bytes = out.take();
    auto replies = parser.feed(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    if (replies.empty()) replies = parser.idle();
    ASSERT_EQ(replies.size(), 1u);
    const auto& r = replies[0];
    EXPECT_EQ(r.error, 0);
    ASSERT_TRUE(r.position.has_value());
    ASSERT_TRUE(r.tag_ranges.has_value());
    EXPECT_LE(r.tag_ranges->size(), 4u);
    for (const auto& tr : *r.tag_ranges) {
      const int idx = w.anchor_index(tr.anchor_addr);
      ASSERT_GE(idx, 0);
      EXPECT_NEAR(tr.anchor_position.x_mm, std::lround(w.anchor_position(static_cast<std::size_t>(idx)).x() * 1000), 1);
      EXPECT_NEAR(tr.distance_mm / 1000.0, w.true_tag_distance(0, static_cast<std::size_t>(idx)), 0.3);
    }
  }
  EXPECT_EQ(parser.stats().frames_dropped, 0u);
}

// Over a real pty: the shell stream with garbage and truncated lines injected. The parser must
// drop exactly the damaged lines and keep the rest.
TEST(BridgeRoundTrip, WireFaultsAreDroppedNotMisread) {
  const fs::path dir = fs::temp_directory_path() / ("uwb_sim_rt_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "d.yaml") << R"(
anchors: [{id: 1, position: [0, 0, 0]}, {id: 2, position: [6, 0, 0]}, {id: 3, position: [6, 5, 0]}, {id: 4, position: [0, 5, 0]}]
devices: [{port: t1, protocol: pans-shell, role: tag, id: 9}]
sim:
  tags: [{id: 9, position: [2, 2, 1]}]
  ranging: {tags: {sigma: 0.02}}
)";
  Emulator e(load_scenario(dir / "d.yaml"));
  e.open();
  std::thread loop([&] { e.run(); });
  {
    testing::SerialClient c((dir / "t1").string());
    ASSERT_TRUE(c.ok());
    c.write("\r\r");
    c.read_until("dwm> ", 1.0);
    c.write("lec\r");
    c.read_until("dwm> ", 1.0);
    uwb::bridge::PansShellParser parser;
    std::string bytes = c.read_for(0.35);
    e.inject(make_fault(FaultKind::Truncate, "t1", 3));
    bytes += c.read_for(0.6);
    e.inject(make_fault(FaultKind::Garbage, "t1", 40));
    bytes += c.read_for(0.5);
    const auto events = parser.feed(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    std::size_t updates = 0;
    for (const auto& ev : events) {
      if (ev.kind != uwb::bridge::ShellEvent::Kind::TagUpdate) continue;
      ++updates;
      ASSERT_EQ(ev.update.anchors.size(), 4u);
      for (const auto& a : ev.update.anchors) EXPECT_NEAR(a.distance_m, 3.0, 2.5);
    }
    // About 14 lines in 1.45 s; 3 truncated and the one the garbage ran into are lost.
    EXPECT_GE(parser.stats().lines_dropped, 3u);
    EXPECT_GE(updates, 8u);
    EXPECT_LE(updates + 3, 16u);
  }
  e.stop();
  loop.join();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace uwb::sim
