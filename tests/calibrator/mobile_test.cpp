// Anchors on moving robots: recalibration with the previous map never flips or jumps the frame.
#include "monte_carlo.hpp"

#include <gtest/gtest.h>

namespace uwb::calibration {
namespace {

TEST(Mobile, DriftingAnchorsStayNearTheBoundWithoutFlips) {
  std::mt19937_64 rng(4001);
  const auto anchors = sim::anchor_specs(6);
  auto truth = sim::random_layout(6, 20.0, rng);
  std::uniform_real_distribution<double> drift(-0.1, 0.1);
  sim::NoiseModel noise;
  const auto sigmas = sim::round_sigmas(anchors, noise);
  Calibrator calibrator;
  std::vector<AnchorPosition> previous;
  double sum_sq = 0.0, sum_crlb = 0.0, worst = 0.0;
  int from_previous = 0;
  const int steps = 300;
  for (int step = 0; step < steps; ++step) {
    // Drift, keeping the geometry sane (anchors apart, anchor 2 off the line 0-1).
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const Eigen::Vector3d old = truth[i];
      truth[i] += Eigen::Vector3d(drift(rng), drift(rng), 0.0);
      const Eigen::Vector2d u = (truth[1] - truth[0]).head<2>().normalized();
      const Eigen::Vector2d w = (truth[2] - truth[0]).head<2>();
      bool ok = std::abs(u.x() * w.y() - u.y() * w.x()) > 2.0;
      for (std::size_t j = 0; j < truth.size(); ++j) ok = ok && (j == i || (truth[j] - truth[i]).norm() > 2.0);
      if (!ok) truth[i] = old;
    }
    const auto round = sim::simulate_round(anchors, truth, noise, rng);
    const Result r = calibrator.calibrate(anchors, round.ranges, previous.empty() ? nullptr : &previous);
    ASSERT_TRUE(r.ok) << "step " << step << ": " << r.reason;
    from_previous += r.chirality_from_previous;
    const auto truth_frame = to_map_frame(anchors, truth, 2);
    for (std::size_t i = 0; i < truth.size(); ++i) worst = std::max(worst, (r.anchors[i].position - truth_frame[i]).norm());
    sum_sq += sim::squared_error(r, truth_frame);
    sum_crlb += crlb(anchors, truth, sigmas, 2).trace_m2;
    previous = r.positions();
  }
  const double ratio = std::sqrt(sum_sq / sum_crlb);
  std::printf("[ MC ] mobile: %d steps, drift +-0.1 m/step, RMSE/sqrt(CRLB) %.3f, worst anchor error %.3f m\n", steps,
              ratio, worst);
  EXPECT_EQ(from_previous, steps - 1);
  EXPECT_LT(worst, 0.25);  // a flip or a frame jump would be metres
  EXPECT_LE(ratio, 1.15);
}

TEST(Mobile, AnchorCrossingTheBaselineDoesNotMirrorTheMap) {
  // Anchor 2 walks across the line through anchors 0 and 1. The cold-start rule (anchor 2 at +y)
  // would mirror the whole map at the crossing; with the previous map the map stays continuous.
  const auto anchors = sim::anchor_specs(5);
  std::vector<Eigen::Vector3d> truth = {{0, 0, 0}, {15, 0, 0}, {7, 4, 0}, {3, 10, 0}, {12, 9, 0}};
  std::mt19937_64 rng(4002);
  sim::NoiseModel noise;
  Calibrator calibrator;
  std::vector<AnchorPosition> previous, previous_cold;
  double max_jump = 0.0, max_jump_cold = 0.0, worst = 0.0;
  for (int step = 0; step <= 80; ++step) {
    truth[2].y() = 4.0 - 0.1 * step;  // ends at y = -4
    const auto round = sim::simulate_round(anchors, truth, noise, rng);
    const Result r = calibrator.calibrate(anchors, round.ranges, previous.empty() ? nullptr : &previous);
    const Result cold = calibrator.calibrate(anchors, round.ranges);
    ASSERT_TRUE(r.ok) << "step " << step << ": " << r.reason;
    ASSERT_TRUE(cold.ok) << "step " << step << ": " << cold.reason;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      worst = std::max(worst, (r.anchors[i].position - truth[i]).norm());  // truth is in the gauge already
      if (!previous.empty()) {
        max_jump = std::max(max_jump, (r.anchors[i].position - previous[i].position).norm());
        max_jump_cold = std::max(max_jump_cold, (cold.anchors[i].position - previous_cold[i].position).norm());
      }
    }
    previous = r.positions();
    previous_cold = cold.positions();
  }
  std::printf("[ MC ] baseline crossing: max step-to-step jump %.3f m with the previous map, %.3f m cold\n", max_jump,
              max_jump_cold);
  EXPECT_LT(max_jump, 0.3);
  EXPECT_LT(worst, 0.2);
  EXPECT_GT(max_jump_cold, 10.0);  // the cold rule mirrors anchors 3 and 4 across the x-axis
}

TEST(Mobile, APoorPreviousMapFallsBackToMds) {
  const auto anchors = sim::anchor_specs(6);
  std::mt19937_64 rng(4003);
  const auto truth = sim::random_layout(6, 20.0, rng);
  const auto round = sim::simulate_round(anchors, truth, sim::NoiseModel{}, rng);
  // A previous map from another deployment: every anchor several metres off.
  std::vector<AnchorPosition> wrong;
  std::uniform_real_distribution<double> u(0.0, 20.0);
  for (const auto& a : anchors) wrong.push_back({a.id, Eigen::Vector3d(u(rng), u(rng), 0.0)});
  const Result r = calibrate(anchors, round.ranges, Options{}, &wrong);
  ASSERT_TRUE(r.ok) << r.reason;
  const auto mirror_free = to_map_frame(anchors, truth, 2);
  // Up to the mirror image (which the previous map is allowed to choose), the map is right.
  double direct = 0.0, mirrored = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    direct = std::max(direct, (r.anchors[i].position - mirror_free[i]).norm());
    const Eigen::Vector3d m(mirror_free[i].x(), -mirror_free[i].y(), mirror_free[i].z());
    mirrored = std::max(mirrored, (r.anchors[i].position - m).norm());
  }
  EXPECT_LT(std::min(direct, mirrored), 0.15);
}

}  // namespace
}  // namespace uwb::calibration
