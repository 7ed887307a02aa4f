// Moving anchors on real-like ranges (issue #15, item 5): 6 robots that drive the paper's way
// (a constant direction plus noise, up to 0.1 m per step), raw TIERS-like ranges (the dwm1001
// model: per-device offsets that persist, per-pair systematic errors that change as the robots
// move and turn, an NLOS tail), one round every 10 steps solved with the deployment's calibrator
// and the previous map. Every round must be answered, in one continuous frame without flips.
#include <gtest/gtest.h>

#include "rigid_alignment.hpp"
#include "simple_fit.hpp"

#include <uwb/calibration/calibrator.hpp>
#include <uwb/sim/dwm1001.hpp>
#include <uwb/sim/world.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {

namespace cal = uwb::calibration;
namespace sim = uwb::sim;

sim::WorldConfig driving_robots(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> heading(-M_PI, M_PI);
  sim::WorldConfig w;
  w.seed = seed;
  w.step_s = 0.5;
  w.area.min = Eigen::Vector3d(-60, -60, 0);
  w.area.max = Eigen::Vector3d(60, 60, 2);
  const std::vector<Eigen::Vector2d> start = {{0, 0}, {7, 0}, {7, 6}, {0, 6}, {3.5, -2}, {3.5, 8}};
  for (std::size_t k = 0; k < start.size(); ++k) {
    sim::EntityConfig e;
    e.id = static_cast<std::uint16_t>(k + 1);
    e.position = Eigen::Vector3d(start[k].x(), start[k].y(), 0.3);
    e.motion.kind = sim::MotionKind::Paper;
    const double a = heading(rng);  // each robot its own direction: the formation deforms and turns
    e.motion.velocity = Eigen::Vector3d(0.02 * std::cos(a), 0.02 * std::sin(a), 0.0);
    e.motion.noise = 0.04;
    e.motion.max_step = 0.1;
    w.anchors.push_back(e);
  }
  w.anchor_ranging = sim::dwm1001_tiers_model();  // raw: what the TIERS firmware reports
  return w;
}

// Mean distance of the map from the truth after the best proper rigid 2-D alignment (rotation and
// translation, no mirror image): a map that flipped to the mirror image of the formation is
// metres off, one that only turned with it (the frame follows the previous map) is not.
// allow_mirror: the best of the rotation and the reflection (shape only).
double rigid_error(const std::vector<cal::AnchorEstimate>& map, const std::vector<Eigen::Vector3d>& truth,
                   bool allow_mirror = false) {
  std::vector<Eigen::Vector2d> m, t;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    m.push_back(map[i].position.head<2>());
    t.push_back(truth[i].head<2>());
  }
  return uwb::test::aligned_error_2d(m, t, allow_mirror);
}

std::vector<cal::PairRange> ranges_of(const sim::RangingRound& round) {
  std::vector<cal::PairRange> out;
  for (std::size_t i = 0; i < round.size(); ++i)
    for (std::size_t j = 0; j < round.size(); ++j) {
      const sim::PairStats& s = round.at(i, j);
      if (i != j && s.valid) out.push_back({round.anchor_ids[i], round.anchor_ids[j], s.mean, s.sd, s.samples});
    }
  return out;
}

cal::Options deployment_defaults() {
  cal::Options o;
  o.estimate_bias = true;
  o.systematic_sigma_m = 0.07;
  o.offset_sigma_m = 0.06;
  o.refuse_ambiguous_outliers = false;
  return o;
}

TEST(Dwm1001Moving, DrivingRobotsAreAllAnsweredInOneFrameWithoutFlips) {
  int rounds = 0, answered = 0;
  double sum = 0.0, worst = 0.0, sum_ls = 0.0;
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    sim::World world(driving_robots(seed));
    cal::Calibrator calibrator(deployment_defaults());
    std::vector<cal::AnchorSpec> specs;
    for (std::size_t i = 0; i < world.anchor_count(); ++i) specs.push_back({world.anchor_id(i), 0.3, std::nullopt, false});
    std::vector<cal::AnchorPosition> previous;
    for (int r = 0; r < 60; ++r, ++rounds) {
      for (int s = 0; s < 10; ++s) world.step();
      const auto ranges = ranges_of(world.anchor_round(5));
      const cal::Result map = calibrator.calibrate(specs, ranges, previous.empty() ? nullptr : &previous);
      const cal::Result ls = cal::calibrate(specs, ranges, uwb::test::least_squares(true));
      // (Solved without the previous map, so its mirror image is the gauge's: compared by shape.)
      if (ls.ok) sum_ls += rigid_error(ls.anchors, world.anchor_positions(), true);
      ASSERT_TRUE(map.ok) << "seed " << seed << " round " << r << ": " << map.reason;
      ++answered;
      const double e = rigid_error(map.anchors, world.anchor_positions());
      sum += e;
      worst = std::max(worst, e);
      previous = map.positions();
    }
  }
  std::printf("[moving] %d of %d rounds answered; mean anchor error after the best rigid alignment %.3f m "
              "(least squares + common bias %.3f m), worst round %.3f m\n",
              answered, rounds, sum / rounds, sum_ls / rounds, worst);
  EXPECT_EQ(answered, rounds);
  EXPECT_LT(worst, 1.0);  // no flip: a mirrored 7 m formation is metres off
  EXPECT_LT(sum / rounds, sum_ls / rounds);
}

}  // namespace
