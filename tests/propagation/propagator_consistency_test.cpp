// Seeded Monte Carlo: the propagated covariance matches the propagated error (NEES), before the
// heading is known (first interval) and after, and the heading estimate is right.
#include "planar_world.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <string>

namespace uwb::propagation::test {
namespace {

struct Nees {
  double anchor1_x = 0.0;  // 1 dof
  double others = 0.0;     // 2 dof per anchor, averaged over anchors 2..
  double propagated_sq = 0.0;  // summed squared error of the propagated map
  double stale_sq = 0.0;       // ... of the last calibrated map, not propagated
  int samples = 0;
};

// Calibrates `intervals` times, `steps` apart, and scores the map just before the next calibration.
Nees monte_carlo(int runs, int intervals, int steps, std::uint64_t seed) {
  Nees n;
  for (int r = 0; r < runs; ++r) {
    PropagatorOptions options;
    options.scale_sigma = 0.02;
    PlanarWorld world(seed + static_cast<std::uint64_t>(r), options.scale_sigma);
    AnchorPropagator propagator(options);
    std::vector<AnchorState> calibrated;
    for (int k = 0; k < intervals; ++k) {
      calibrated = world.calibrate();
      EXPECT_EQ(propagator.on_calibration(calibrated), "");
      for (int t = 0; t < steps; ++t)
        for (const auto& inc : world.step()) EXPECT_EQ(propagator.on_odometry(inc), "");
    }
    const auto truth = world.gauge_truth();
    const auto map = propagator.propagated();
    const Eigen::Vector2d e1 = (map[1].position - truth[1]).head<2>();
    n.anchor1_x += e1.x() * e1.x() / map[1].covariance(0, 0);
    for (std::size_t i = 2; i < map.size(); ++i) {
      const Eigen::Vector2d e = (map[i].position - truth[i]).head<2>();
      n.others += e.dot(map[i].covariance.topLeftCorner<2, 2>().inverse() * e) / static_cast<double>(map.size() - 2);
    }
    for (std::size_t i = 1; i < map.size(); ++i) {
      n.propagated_sq += (map[i].position - truth[i]).head<2>().squaredNorm();
      n.stale_sq += (calibrated[i].position - truth[i]).head<2>().squaredNorm();
    }
    ++n.samples;
  }
  n.anchor1_x /= n.samples;
  n.others /= n.samples;
  return n;
}

// 400 runs: the mean of 400 chi-square(2) draws has SD 0.1, of chi-square(1) 0.07.
TEST(PropagatorConsistency, NeesBeforeTheHeadingIsKnown) {
  const Nees n = monte_carlo(400, 1, 10, 1000);
  RecordProperty("nees_2dof", std::to_string(n.others));
  RecordProperty("nees_1dof", std::to_string(n.anchor1_x));
  EXPECT_NEAR(n.others, 2.0, 0.45);
  EXPECT_NEAR(n.anchor1_x, 1.0, 0.3);
}

TEST(PropagatorConsistency, NeesWithEstimatedHeading) {
  const Nees n = monte_carlo(400, 4, 10, 2000);
  RecordProperty("nees_2dof", std::to_string(n.others));
  RecordProperty("nees_1dof", std::to_string(n.anchor1_x));
  RecordProperty("propagated_over_stale_sq", std::to_string(n.propagated_sq / n.stale_sq));
  EXPECT_NEAR(n.others, 2.0, 0.45);
  EXPECT_NEAR(n.anchor1_x, 1.0, 0.3);
  // And it is worth it: the propagated map is far closer to the truth than the stale one.
  EXPECT_LT(n.propagated_sq, 0.25 * n.stale_sq);
}

TEST(PropagatorConsistency, HeadingEstimateWithinItsSigma) {
  int inside = 0;
  const int runs = 200;
  for (int r = 0; r < runs; ++r) {
    PropagatorOptions options;
    PlanarWorld world(3000 + static_cast<std::uint64_t>(r), options.scale_sigma);
    AnchorPropagator propagator(options);
    EXPECT_FALSE(propagator.heading_known());
    for (int k = 0; k < 4; ++k) {
      ASSERT_EQ(propagator.on_calibration(world.calibrate()), "");
      for (int t = 0; t < 10; ++t)
        for (const auto& inc : world.step()) ASSERT_EQ(propagator.on_odometry(inc), "");
    }
    ASSERT_EQ(propagator.on_calibration(world.calibrate()), "");
    ASSERT_TRUE(propagator.heading_known());
    EXPECT_LT(propagator.heading_sigma_rad(), 0.2);
    if (std::abs(wrap_angle(propagator.heading_rad() - world.true_heading())) < 2.0 * propagator.heading_sigma_rad())
      ++inside;
  }
  // 2 sigma holds 95 % for a consistent estimate; 85 % leaves room for the linearisation.
  EXPECT_GT(inside, runs * 85 / 100);
}

}  // namespace
}  // namespace uwb::propagation::test
