// Map frames with fixed anchors (docs/interfaces.md, The map frame), known heights, and full 3-D.
#include "monte_carlo.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace uwb::calibration {
namespace {

using sim::Case;
using sim::Layout;

sim::Outcome run_and_print(const char* label, const Case& c, const Options& o = {}) {
  const sim::Outcome out = sim::run_case(c, o);
  sim::print_outcome(label, c, out);
  return out;
}

TEST(Frames, TwoFixedAnchorsIn2dFollowTheMirrorRule) {
  Case c;
  c.anchors = 6;
  c.layout = Layout::Random;
  c.trials = 300;
  c.fixed = {0, 1};
  c.seed = 5001;
  const sim::Outcome o = run_and_print("Robust, 2 fixed (2-D)", c);
  EXPECT_EQ(o.refused, 0) << o.first_refusal;
  EXPECT_LE(o.ratio(), 1.10);

  // Explicitly: others to the right of fixed 1 -> fixed 2 come out mirrored to its left.
  auto anchors = sim::anchor_specs(5);
  const std::vector<Eigen::Vector3d> truth = {{2, 3, 0}, {12, 3, 0}, {4, -6, 0}, {9, -8, 0}, {7, -2, 0}};
  for (int k : {0, 1}) {
    anchors[static_cast<std::size_t>(k)].fixed = true;
    anchors[static_cast<std::size_t>(k)].position = truth[static_cast<std::size_t>(k)];
  }
  std::mt19937_64 rng(5);
  const auto round = sim::simulate_round(anchors, truth, sim::NoiseModel{}, rng);
  const Result r = calibrate(anchors, round.ranges);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.anchors[0].position, truth[0]);
  EXPECT_EQ(r.anchors[1].position, truth[1]);
  EXPECT_TRUE(r.anchors[0].is_fixed && !r.anchors[2].is_fixed);
  EXPECT_EQ(r.anchors[0].covariance.norm(), 0.0);
  for (std::size_t i = 2; i < truth.size(); ++i) {
    EXPECT_GT(r.anchors[i].position.y(), 3.0) << i;  // left of +x from (2,3)
    const Eigen::Vector3d mirror(truth[i].x(), 6.0 - truth[i].y(), 0.0);
    EXPECT_LT((r.anchors[i].position - mirror).norm(), 0.1) << i;
  }
}

TEST(Frames, ThreeFixedAnchorsPinThe2dFrame) {
  Case c;
  c.anchors = 7;
  c.layout = Layout::Random;
  c.trials = 300;
  c.fixed = {1, 3, 5};
  c.seed = 5002;
  const sim::Outcome o = run_and_print("Robust, 3 fixed (2-D)", c);
  EXPECT_EQ(o.refused, 0) << o.first_refusal;
  EXPECT_LE(o.ratio(), 1.10);
}

TEST(Frames, OneFixedAnchorTranslatesTheGauge) {
  Case c;
  c.anchors = 6;
  c.layout = Layout::Random;
  c.trials = 300;
  c.fixed = {2};
  c.seed = 5003;
  const sim::Outcome o = run_and_print("Robust, 1 fixed (2-D)", c);
  EXPECT_EQ(o.refused, 0) << o.first_refusal;
  EXPECT_LE(o.ratio(), 1.10);
  // The rule: the fixed anchor where it is, the first other anchor on +x from it.
  auto anchors = sim::anchor_specs(4);
  const std::vector<Eigen::Vector3d> truth = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}};
  anchors[2].fixed = true;
  anchors[2].position = Eigen::Vector3d(100, 50, 0);
  const auto frame = to_map_frame(anchors, truth, 2);
  EXPECT_NEAR((frame[2] - Eigen::Vector3d(100, 50, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(frame[0].y(), 50.0, 1e-9);
  EXPECT_GT(frame[0].x(), 100.0);
}

TEST(Frames, KnownHeightsIn2d) {
  Case c;
  c.anchors = 8;
  c.layout = Layout::Random;
  c.trials = 500;
  c.z_max_m = 3.0;
  c.give_heights = true;
  c.seed = 5004;
  const sim::Outcome o = run_and_print("Robust, 2-D, heights 0-3 m", c);
  EXPECT_EQ(o.refused, 0) << o.first_refusal;
  EXPECT_LE(o.ratio(), 1.10);
}

TEST(Frames, Full3d) {
  Case c;
  c.anchors = 8;
  c.layout = Layout::Random;
  c.trials = 500;
  c.z_max_m = 8.0;
  c.dimensions = 3;
  c.seed = 5005;
  Options o;
  o.dimensions = 3;
  const sim::Outcome gauge = run_and_print("Robust, 3-D gauge", c, o);
  EXPECT_EQ(gauge.refused, 0) << gauge.first_refusal;
  EXPECT_LE(gauge.ratio(), 1.15);
  c.fixed = {0, 1, 2};  // three fixed: the mirror rule across their plane
  c.others_beside_fixed = true;
  c.seed = 5006;
  const sim::Outcome three = run_and_print("Robust, 3-D, 3 fixed", c, o);
  EXPECT_EQ(three.refused, 0) << three.first_refusal;
  EXPECT_LE(three.ratio(), 1.15);
  c.fixed = {0, 3};  // two fixed: gauge turned onto their line
  c.others_beside_fixed = false;
  c.seed = 5007;
  const sim::Outcome two = run_and_print("Robust, 3-D, 2 fixed", c, o);
  EXPECT_EQ(two.refused, 0) << two.first_refusal;
  EXPECT_LE(two.ratio(), 1.15);
}

TEST(Frames, ThreeFixedIn3dMirrorRule) {
  auto anchors = sim::anchor_specs(6);
  const std::vector<Eigen::Vector3d> truth = {{0, 0, 2}, {10, 0, 2}, {0, 10, 2}, {3, 3, -4}, {8, 6, -1}, {2, 9, -6}};
  for (int k : {0, 1, 2}) {
    anchors[static_cast<std::size_t>(k)].fixed = true;
    anchors[static_cast<std::size_t>(k)].position = truth[static_cast<std::size_t>(k)];
  }
  std::mt19937_64 rng(6);
  const auto round = sim::simulate_round(anchors, truth, sim::NoiseModel{}, rng);
  Options o;
  o.dimensions = 3;
  const Result r = calibrate(anchors, round.ranges, o);
  ASSERT_TRUE(r.ok) << r.reason;
  // (p2-p1) x (p3-p1) points to +z: the others must come out above z = 2 (mirrored).
  for (std::size_t i = 3; i < truth.size(); ++i) {
    const Eigen::Vector3d mirror(truth[i].x(), truth[i].y(), 4.0 - truth[i].z());
    EXPECT_LT((r.anchors[i].position - mirror).norm(), 0.2) << i;
  }
}

}  // namespace
}  // namespace uwb::calibration
