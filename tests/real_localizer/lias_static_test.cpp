// LIAS static run (tests/data/real/lias_static_pos4, MIT): 3 DWM1001 tags at surveyed points
// under 8 surveyed anchors at ~1.04 m, 1000 updates each, every range long by the anchors' and
// the tag's antenna delays (+0.18 m on average). Replayed through uwb::localization with the
// shared range model (range_model defaults: systematic 0.07 m) and the tag offset tracker, as the
// localizer node runs it (with the anchor offset learner). The map carries no range offsets (0/0),
// so "map offsets" change nothing here. Thresholds are what this run achieves, with a small margin.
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

// The same run as the localizer before issue #25 solved it: a new tag's prior N(0, 0.15^2), each
// update with its tracked prior alone (no re-solve with the offset free).
Score before_issue_25(ReplayConfig c) {
  c.offset = TagOffset::kTrackedPriorOnly;
  c.tracker.first_sigma_m = c.tracker.initial_sigma_m;
  return replay(lias(), c);
}

void expect_honest(const Score& s, int dimensions) {
  EXPECT_EQ(s.fixed, s.updates);
  for (int k = 0; k < dimensions; ++k) EXPECT_GE(s.coverage[k], 0.95) << "axis " << k;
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

struct LearnerVariants {
  Score none, oracle, learnt;
  Score split, split_none;                  // learn on the first half (then frozen), score the second
  Score held_out[3], held_out_none[3];      // per tag: learn from the other two, score it
};

void print(const std::string& label, const Score& s, int dims) {
  std::printf("[lias] %s\n", describe(label, s, dims).c_str());
}

// The anchor offset learner on this run: everything learnt from everything, and the two fair
// splits, each beside the same updates without the learner and with the truth's anchor offsets.
LearnerVariants learner_variants(int dims) {
  const std::size_t half = lias().updates.size() / 2;
  ReplayConfig base = node_config(dims, TagOffset::kTracked);
  if (dims == 3) base.options.height_prior_sigma_m = 0.3;
  LearnerVariants v;
  v.none = replay(lias(), base);
  ReplayConfig oracle = base;
  oracle.known_anchor_offsets = oracle_anchor_offsets(lias());
  v.oracle = replay(lias(), oracle);
  v.learnt = replay(lias(), with_learner(base));
  ReplayConfig split = with_learner(base);
  split.learn_from = [half](std::size_t i, const TagUpdate&) { return i < half; };
  split.score = [half](std::size_t i, const TagUpdate&) { return i >= half; };
  v.split = replay(lias(), split);
  ReplayConfig split_none = base;
  split_none.score = split.score;
  v.split_none = replay(lias(), split_none);
  for (int k = 0; k < 3; ++k) {
    const std::uint16_t held = static_cast<std::uint16_t>(100 + k);
    ReplayConfig loto = with_learner(base);
    loto.learn_from = [held](std::size_t, const TagUpdate& u) { return u.tag != held; };
    loto.score = [held](std::size_t, const TagUpdate& u) { return u.tag == held; };
    v.held_out[k] = replay(lias(), loto);
    ReplayConfig none = base;
    none.score = loto.score;
    v.held_out_none[k] = replay(lias(), none);
  }
  const std::string d = std::to_string(dims) + "-D" + (dims == 3 ? " z prior 0.3 " : " ");
  print(d + "no learner                 ", v.none, dims);
  print(d + "oracle anchor offsets      ", v.oracle, dims);
  print(d + "learner, all updates       ", v.learnt, dims);
  const auto truth = oracle_anchor_offsets(lias());
  for (const auto& [id, e] : v.learnt.learnt) {
    std::printf("[lias]   anchor %u learnt %+.3f m (sd %.3f), truth %+.3f m\n", id, e.offset_m,
                std::sqrt(e.variance_m2), truth.at(id));
  }
  print(d + "2nd half, learnt on 1st    ", v.split, dims);
  print(d + "2nd half, no learner       ", v.split_none, dims);
  for (int k = 0; k < 3; ++k) {
    print(d + "tag " + std::to_string(100 + k) + ", learnt on others ", v.held_out[k], dims);
    print(d + "tag " + std::to_string(100 + k) + ", no learner       ", v.held_out_none[k], dims);
  }
  return v;
}

// What the learner can and cannot do here. The tags stand still within 0.3 m of each other, 2-5 m
// from the anchors: the offset pattern that moves a fix is the one that mimics a move of the
// tag, and three nearly equal geometries cannot tell the two apart (the truth's offsets would
// give 0.0525 m). The learner, counting a standing tag's pair errors as one draw, learns only the
// part of the offsets its residuals show, which moves no fix: on every held-out part it is
// within a few mm of no learner, better or worse. Trusting the 1000 updates per pair as
// independent (systematic 0) fits the pair errors into tag moves: 0.27 m. Where tags move
// (test_anchor_offset_learner) the same learner comes within a few % of the oracle.
TEST(LiasStatic, AnchorOffsetLearner) {
  for (int dims : {2, 3}) {
    const LearnerVariants v = learner_variants(dims);
    EXPECT_LE(v.oracle.mean_horizontal_m, 0.055);
    for (const Score* s : {&v.learnt, &v.split}) expect_honest(*s, dims);
    EXPECT_LE(v.learnt.mean_horizontal_m, v.none.mean_horizontal_m + 0.002);
    EXPECT_LE(v.split.mean_horizontal_m, v.split_none.mean_horizontal_m + 0.002);
    for (int k = 0; k < 3; ++k) {
      expect_honest(v.held_out[k], dims);
      EXPECT_LE(v.held_out[k].mean_horizontal_m, v.held_out_none[k].mean_horizontal_m + 0.002);
    }
  }
}


// Issue #16's target, 0.08 m, is missed by a millimetre (0.0807 m; 0.0803 m without the anchor
// offset learner): what is left is the anchors' own offsets (spread ~0.06 m; known, 0.0525 m),
// which on this static run only a map with range offsets removes (see AnchorOffsetLearner).
TEST(LiasStatic, TwoDimensionalWithTheTrackedTagOffset) {
  const Score s = replay(lias(), with_learner(node_config(2, TagOffset::kTracked)));
  const Score before = before_issue_25(with_learner(node_config(2, TagOffset::kTracked)));
  std::printf("[lias] %s\n", describe("2-D node", s, 2).c_str());
  std::printf("[lias] %s\n", describe("2-D node before #25", before, 2).c_str());
  expect_honest(s, 2);
  EXPECT_LE(s.mean_horizontal_m, before.mean_horizontal_m + 0.001);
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
  const Score s = replay(lias(), with_learner(node_config(3, TagOffset::kTracked)));
  const Score before = before_issue_25(with_learner(node_config(3, TagOffset::kTracked)));
  std::printf("[lias] %s\n", describe("3-D node", s, 3).c_str());
  std::printf("[lias] %s\n", describe("3-D node before #25", before, 3).c_str());
  expect_honest(s, 3);
  EXPECT_LE(s.mean_horizontal_m, before.mean_horizontal_m + 0.001);
  EXPECT_LE(s.mean_horizontal_m, 0.115);
  EXPECT_LE(s.p95_horizontal_m, 0.162);
}

// With a height prior N(tag_height, 0.3^2) (localizer.height_prior_sigma_m) 3-D is as good as
// 2-D; Variants shows the same with tag_height 0.2 m off the truth either way.
TEST(LiasStatic, ThreeDimensionalWithAHeightPrior) {
  ReplayConfig c = with_learner(node_config(3, TagOffset::kTracked));
  c.options.height_prior_sigma_m = 0.3;
  const Score s = replay(lias(), c);
  const Score before = before_issue_25(c);
  std::printf("[lias] %s\n", describe("3-D node, height prior 0.3 m", s, 3).c_str());
  std::printf("[lias] %s\n", describe("3-D node, height prior, before #25", before, 3).c_str());
  expect_honest(s, 3);
  EXPECT_LE(s.mean_horizontal_m, before.mean_horizontal_m + 0.001);
  EXPECT_LE(s.mean_horizontal_m, 0.083);
  EXPECT_LE(s.p95_horizontal_m, 0.135);
}

}  // namespace
}  // namespace uwb::real_data
