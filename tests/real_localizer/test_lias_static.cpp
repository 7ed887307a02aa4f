// LIAS static run (tests/data/real/lias_static_pos4, MIT): 3 DWM1001 tags at surveyed points
// under 8 surveyed anchors at ~1.04 m, 1000 updates each, every range long by the anchors' and
// the tag's antenna delays (+0.18 m on average). Replayed through uwb::localization with the
// shared range model (range_model defaults: systematic 0.07 m) and the tag offset tracker, as the
// localizer node runs it. The map carries no range offsets (0/0), so "map offsets" change nothing
// here. Thresholds are what this run achieves, with a small margin.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "replay.hpp"

namespace uwb::real_data {
namespace {

const Run& lias() {
  static const Run run = load_run(std::string(UWB_REAL_DATA_DIR) + "/lias_static_pos4");
  return run;
}

// The node's settings (localizer_node.cpp, solver_options): range_model floor, and a fix even
// where the mirror image across the anchors' plane fits as well.
ReplayConfig node_config(int dimensions, TagOffset offset) {
  ReplayConfig c;
  c.options.dimensions = dimensions;
  c.options.tag_height = 0.971;  // deploy.yaml: localizer.tag_height
  c.options.systematic_sigma_m = 0.07;
  c.options.refuse_ambiguous = false;
  c.options.outliers_long_only = true;
  c.options.outlier_false_alarm = 0.01;
  c.offset = offset;
  return c;
}

TEST(LiasStatic, LoadsTheWholeRun) {
  ASSERT_EQ(lias().anchors.size(), 8u);
  ASSERT_EQ(lias().updates.size(), 3000u);
  for (const TagUpdate& u : lias().updates) ASSERT_EQ(u.ranges.size(), 8u) << "seq " << u.seq;
}

// Every variant, printed for the record (docs and the issue quote these lines).
TEST(LiasStatic, Variants) {
  for (int dims : {2, 3}) {
    ReplayConfig before = node_config(dims, TagOffset::kNone);
    before.options.systematic_sigma_m = 0.0;  // and the outlier test as it was
    before.options.outliers_long_only = false;
    before.options.outlier_false_alarm = 1e-3;
    const std::string d = std::to_string(dims) + "-D ";
    std::printf("[lias] %s\n", describe(d + "before (stddev only)   ", replay(lias(), before), dims).c_str());
    std::printf("[lias] %s\n", describe(d + "systematic floor      ", replay(lias(), node_config(dims, TagOffset::kNone)), dims).c_str());
    std::printf("[lias] %s\n", describe(d + "+ offset per update   ", replay(lias(), node_config(dims, TagOffset::kPerUpdate)), dims).c_str());
    std::printf("[lias] %s\n", describe(d + "+ offset tracked      ", replay(lias(), node_config(dims, TagOffset::kTracked)), dims).c_str());
  }
  // 3-D with a height prior N(tag_height, 0.3^2), also with tag_height 0.2 m off the truth.
  for (double height : {0.971, 0.771, 1.171}) {
    ReplayConfig c = node_config(3, TagOffset::kTracked);
    c.options.height_prior_sigma_m = 0.3;
    c.options.tag_height = height;
    char label[64];
    std::snprintf(label, sizeof label, "3-D tracked, z ~ N(%.3f, 0.3^2)", height);
    std::printf("[lias] %s\n", describe(label, replay(lias(), c), 3).c_str());
  }
}

// The anchors' offsets from the truth (an oracle no deployment has): each pair's mean error
// d - |truth - a| split into a per-tag and a per-anchor part (two-way additive fit), the anchors'
// part about its mean.
std::map<std::uint16_t, double> oracle_anchor_offsets(const Run& run) {
  std::map<std::pair<std::uint16_t, std::uint16_t>, std::pair<double, int>> pair;  // (tag, anchor)
  for (const TagUpdate& u : run.updates) {
    for (const auto& r : u.ranges) {
      auto& p = pair[{u.tag, r.anchor_id}];
      p.first += r.distance_m - (u.truth - r.anchor_position).norm();
      ++p.second;
    }
  }
  std::map<std::uint16_t, double> tag_mean, anchor;
  std::map<std::uint16_t, int> tag_n;
  for (const auto& [key, p] : pair) {
    tag_mean[key.first] += p.first / p.second;
    ++tag_n[key.first];
  }
  for (auto& [tag, m] : tag_mean) m /= tag_n[tag];
  for (const auto& [key, p] : pair) anchor[key.second] += (p.first / p.second - tag_mean[key.first]) / tag_n.size();
  return anchor;
}

ReplayConfig with_learner(ReplayConfig c) {
  c.learn_anchor_offsets = true;
  c.learner.systematic_sigma_m = c.options.systematic_sigma_m;
  return c;
}

TEST(LiasStatic, AnchorOffsetVariants) {
  const auto oracle = oracle_anchor_offsets(lias());
  for (const auto& [id, o] : oracle) std::printf("[lias] oracle anchor %u offset %+.3f m\n", id, o);
  const std::size_t half = lias().updates.size() / 2;
  for (int dims : {2, 3}) {
    ReplayConfig base = node_config(dims, TagOffset::kTracked);
    if (dims == 3) base.options.height_prior_sigma_m = 0.3;
    const std::string d = std::to_string(dims) + "-D ";
    std::printf("[lias] %s\n", describe(d + "no learner            ", replay(lias(), base), dims).c_str());
    ReplayConfig o = base;
    o.known_anchor_offsets = oracle;
    std::printf("[lias] %s\n", describe(d + "oracle anchor offsets ", replay(lias(), o), dims).c_str());
    const ReplayConfig all = with_learner(base);
    const Score s = replay(lias(), all);
    std::printf("[lias] %s\n", describe(d + "learner, all updates  ", s, dims).c_str());
    for (const auto& [id, e] : s.learnt) std::printf("[lias]   anchor %u learnt %+.3f sd %.3f (oracle %+.3f)\n", id, e.offset_m, std::sqrt(e.variance_m2), oracle.at(id));
    ReplayConfig split = with_learner(base);
    split.learn_from = [half](std::size_t i, const TagUpdate&) { return i < half; };
    split.score = [half](std::size_t i, const TagUpdate&) { return i >= half; };
    std::printf("[lias] %s\n", describe(d + "learn 1st half, score 2nd", replay(lias(), split), dims).c_str());
    ReplayConfig second = base;
    second.score = split.score;
    std::printf("[lias] %s\n", describe(d + "no learner, 2nd half  ", replay(lias(), second), dims).c_str());
    for (std::uint16_t held : {100, 101, 102}) {
      ReplayConfig loto = with_learner(base);
      loto.learn_from = [held](std::size_t, const TagUpdate& u) { return u.tag != held; };
      loto.score = [held](std::size_t, const TagUpdate& u) { return u.tag == held; };
      ReplayConfig none = base;
      none.score = loto.score;
      std::printf("[lias] %s\n", describe(d + "tag " + std::to_string(held) + " held out, learner", replay(lias(), loto), dims).c_str());
      std::printf("[lias] %s\n", describe(d + "tag " + std::to_string(held) + " no learner     ", replay(lias(), none), dims).c_str());
    }
  }
}

void expect_honest(const Score& s, int dimensions) {
  EXPECT_EQ(s.fixed, s.updates);
  for (int k = 0; k < dimensions; ++k) EXPECT_GE(s.coverage[k], 0.95) << "axis " << k;
}

// Issue #16's target, 0.08 m, is met to the millimetre: what is left is the anchors' own offsets
// (spread ~0.06 m), which only a map with range offsets removes.
TEST(LiasStatic, TwoDimensionalWithTheTrackedTagOffset) {
  const Score s = replay(lias(), node_config(2, TagOffset::kTracked));
  std::printf("[lias] %s\n", describe("2-D node", s, 2).c_str());
  expect_honest(s, 2);
  EXPECT_LE(s.mean_horizontal_m, 0.083);
  EXPECT_LE(s.p95_horizontal_m, 0.135);
  EXPECT_LE(s.left_out, 10);  // biased ranges are kept (1191 of 3000 updates left one out before)
  EXPECT_GT(s.mean_offset_m, 0.15);  // the +0.18 m the ranges read long, less what x, y absorb
}

// 3-D misses the 0.08 m target (0.112 m): the anchors lie in one plane 7 cm above the tags, where
// a height dz off that plane lengthens range i by ~dz^2 / (2 r_i), nearly a common offset, so the
// fit trades the tag offset (prior N(0, 0.15^2)) against |dz| ~ 1 m and the horizontal position
// follows. z's sigma says so (median 1.5 m: the mirror image across the anchors' plane fits as
// well and the covariance covers both); the horizontal error is still below plain 3-D least
// squares (0.117 m). Knowledge of the height (2-D, or the height prior below) brings it to 0.08 m.
TEST(LiasStatic, ThreeDimensionalWithTheTrackedTagOffset) {
  const Score s = replay(lias(), node_config(3, TagOffset::kTracked));
  std::printf("[lias] %s\n", describe("3-D node", s, 3).c_str());
  expect_honest(s, 3);
  EXPECT_LE(s.mean_horizontal_m, 0.115);
  EXPECT_LE(s.p95_horizontal_m, 0.162);
}

// With a height prior N(tag_height, 0.3^2) (localizer.height_prior_sigma_m) 3-D is as good as
// 2-D; Variants shows the same with tag_height 0.2 m off the truth either way.
TEST(LiasStatic, ThreeDimensionalWithAHeightPrior) {
  ReplayConfig c = node_config(3, TagOffset::kTracked);
  c.options.height_prior_sigma_m = 0.3;
  const Score s = replay(lias(), c);
  std::printf("[lias] %s\n", describe("3-D node, height prior 0.3 m", s, 3).c_str());
  expect_honest(s, 3);
  EXPECT_LE(s.mean_horizontal_m, 0.083);
  EXPECT_LE(s.p95_horizontal_m, 0.135);
}

}  // namespace
}  // namespace uwb::real_data
