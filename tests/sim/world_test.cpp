// The world: reproducibility, bounds, rounds and tag ranging.
#include <stdexcept>

#include <gtest/gtest.h>

#include "uwb/sim/world.hpp"
#include "world_fixture.hpp"

namespace uwb::sim {
namespace {

using testing::paper_world;

void expect_same_round(const RangingRound& a, const RangingRound& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.pairs.size(); ++k) {
    EXPECT_EQ(a.pairs[k].valid, b.pairs[k].valid);
    EXPECT_EQ(a.pairs[k].mean, b.pairs[k].mean);
    EXPECT_EQ(a.pairs[k].sd, b.pairs[k].sd);
  }
}

TEST(World, SameSeedSameWorld) {
  World a(paper_world(123)), b(paper_world(123));
  for (int s = 0; s < 200; ++s) {
    a.step();
    b.step();
    for (std::size_t i = 0; i < a.anchor_count(); ++i) ASSERT_EQ(a.anchor_position(i), b.anchor_position(i));
    for (std::size_t i = 0; i < a.tag_count(); ++i) ASSERT_EQ(a.tag_position(i), b.tag_position(i));
    if (s % 10 == 0) expect_same_round(a.anchor_round(5), b.anchor_round(5));
    const auto ra = a.tag_ranges(s % 3), rb = b.tag_ranges(s % 3);
    for (std::size_t k = 0; k < ra.size(); ++k) {
      ASSERT_EQ(ra[k].valid, rb[k].valid);
      ASSERT_EQ(ra[k].distance, rb[k].distance);
    }
  }
}

TEST(World, DifferentSeedDifferentWorld) {
  World a(paper_world(1)), b(paper_world(2));
  for (int s = 0; s < 20; ++s) {
    a.step();
    b.step();
  }
  EXPECT_NE(a.anchor_position(0), b.anchor_position(0));
}

TEST(World, RangingDoesNotChangeTrajectories) {
  World a(paper_world(9)), b(paper_world(9));
  for (int s = 0; s < 100; ++s) {
    a.step();
    b.step();
    for (int k = 0; k < 7; ++k) b.tag_ranges(0);
    b.anchor_round(10);
  }
  for (std::size_t i = 0; i < a.anchor_count(); ++i) EXPECT_EQ(a.anchor_position(i), b.anchor_position(i));
  for (std::size_t i = 0; i < a.tag_count(); ++i) EXPECT_EQ(a.tag_position(i), b.tag_position(i));
}

TEST(World, StaysInTheAreaAndDriftsAtMostATenthPerStep) {
  World w(paper_world(5));
  for (int s = 0; s < 2000; ++s) {
    std::vector<Eigen::Vector3d> before = w.anchor_positions();
    w.step();
    for (std::size_t i = 0; i < w.anchor_count(); ++i) {
      ASSERT_TRUE(w.config().area.contains(w.anchor_position(i)));
      const Eigen::Vector3d d = w.anchor_position(i) - before[i];
      ASSERT_LE(d.cwiseAbs().maxCoeff(), 0.1 + 1e-12);
    }
    for (std::size_t i = 0; i < w.tag_count(); ++i) ASSERT_TRUE(w.config().area.contains(w.tag_position(i)));
  }
  EXPECT_EQ(w.step_count(), 2000u);
  EXPECT_DOUBLE_EQ(w.time(), 1000.0);
}

TEST(World, RoundHasEveryOrderedPairAndAnEmptyDiagonal) {
  WorldConfig c = paper_world(3);
  c.anchor_ranging = RangingModel{};
  c.anchor_ranging.sigma = 0.0;
  World w(c);
  w.step();
  const RangingRound r = w.anchor_round(5);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r.anchor_ids, (std::vector<uint16_t>{1, 2, 3, 4}));
  EXPECT_EQ(r.step, 1u);
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t j = 0; j < 4; ++j) {
      const PairStats& p = r.at(i, j);
      if (i == j) {
        EXPECT_FALSE(p.valid);
        continue;
      }
      ASSERT_TRUE(p.valid);
      EXPECT_EQ(p.samples, 5);
      EXPECT_NEAR(p.mean, quantise(w.true_anchor_distance(i, j), 0.01), 1e-9);
      EXPECT_LE(w.true_anchor_distance(i, j) - p.mean, 0.01);
    }
  }
}

TEST(World, TagRangesCoverEveryAnchor) {
  WorldConfig c = paper_world(3);
  c.tag_ranging.sigma = 0.0;
  World w(c);
  for (std::size_t t = 0; t < w.tag_count(); ++t) {
    const auto r = w.tag_ranges(t);
    ASSERT_EQ(r.size(), 4u);
    for (std::size_t a = 0; a < 4; ++a) {
      EXPECT_EQ(r[a].anchor_id, w.anchor_id(a));
      ASSERT_TRUE(r[a].valid);
      EXPECT_NEAR(r[a].distance, w.true_tag_distance(t, a), 0.001);
    }
  }
  EXPECT_EQ(w.tag_index(0x1002), 1);
  EXPECT_EQ(w.anchor_index(3), 2);
  EXPECT_EQ(w.anchor_index(99), -1);
}

TEST(World, BadConfigsAreRejectedWithAReason) {
  auto rejects = [](WorldConfig c, const std::string& word) {
    try {
      World w(std::move(c));
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted; expected a complaint about " << word;
  };
  WorldConfig c = paper_world(1);
  c.step_s = 0;
  rejects(c, "step_s");
  c = paper_world(1);
  c.anchors[1].id = 1;
  rejects(c, "duplicate anchor 1");
  c = paper_world(1);
  c.anchors[2].position.x() = 100;
  rejects(c, "outside the area");
  c = paper_world(1);
  c.tags[0].motion.weights = {1, 1};
  rejects(c, "weight");
  c = paper_world(1);
  c.anchor_ranging.sigma = -0.1;
  rejects(c, "anchor ranging: sigma");
  c = paper_world(1);
  c.anchors[0].motion.kind = MotionKind::InHull;
  rejects(c, "in_hull motion is for tags");
}

}  // namespace
}  // namespace uwb::sim
