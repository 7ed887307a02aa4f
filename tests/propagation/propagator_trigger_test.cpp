// The recalibration trigger fires when the propagated sigma passes the threshold, and not before.
#include <uwb/propagation/anchor_propagator.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace uwb::propagation {
namespace {

std::vector<AnchorState> exact_square() {
  return {{1, {0, 0, 0}, Eigen::Matrix3d::Zero()},
          {2, {8, 0, 0}, Eigen::Matrix3d::Zero()},
          {3, {8, 6, 0}, Eigen::Matrix3d::Zero()},
          {4, {0, 6, 0}, Eigen::Matrix3d::Zero()}};
}

TEST(PropagatorTrigger, DueWithoutAMap) {
  AnchorPropagator p;
  EXPECT_TRUE(p.recalibration_due());
  EXPECT_TRUE(std::isinf(p.max_sigma_m()));
  EXPECT_TRUE(p.propagated().empty());
}

// Heading unknown, exact map, noise-free odometry: anchor 4 moving |D| is anywhere on a circle of
// radius |D|, sigma |D| / sqrt(2) per axis; the gauge (anchors 1..3 still) does not change it.
TEST(PropagatorTrigger, FiresWhenTheCircleOfUnknownHeadingPassesTheThreshold) {
  PropagatorOptions o;
  o.scale_sigma = 0.0;
  o.trigger_sigma_m = 0.1;
  AnchorPropagator p(o);
  ASSERT_EQ(p.on_calibration(exact_square()), "");
  EXPECT_FALSE(p.recalibration_due());
  EXPECT_NEAR(p.max_sigma_m(), 0.0, 1e-9);
  OdometryIncrement inc;
  inc.anchor_id = 4;
  inc.displacement = {0.01, 0.0};
  for (int k = 1; k <= 14; ++k) {
    ASSERT_EQ(p.on_odometry(inc), "");
    EXPECT_NEAR(p.max_sigma_m(), 0.01 * k / std::sqrt(2.0), 1e-6) << k;
    EXPECT_FALSE(p.recalibration_due()) << k;  // 0.14 / sqrt 2 = 0.099
  }
  ASSERT_EQ(p.on_odometry(inc), "");
  EXPECT_TRUE(p.recalibration_due());  // 0.15 / sqrt 2 = 0.106
  // The unknown heading leaves the mean where it was.
  EXPECT_NEAR((p.propagated()[3].position - Eigen::Vector3d(0, 6, 0)).norm(), 0.0, 1e-9);
  // A new map resets the odometry sums.
  ASSERT_EQ(p.on_calibration(exact_square()), "");
  EXPECT_FALSE(p.recalibration_due());
}

// With the heading known and odometry noise only, sigma grows like sqrt(steps): the trigger fires
// at the step the random walk predicts.
TEST(PropagatorTrigger, FiresAtTheStepTheOdometryNoisePredicts) {
  PropagatorOptions o;
  o.scale_sigma = 0.0;
  o.heading_drift_sigma_rad = 0.0;
  o.trigger_sigma_m = 0.05;
  AnchorPropagator p(o);
  // Two calibrations with anchor 4 moved by known odometry make the heading known (0 rad).
  ASSERT_EQ(p.on_calibration(exact_square()), "");
  OdometryIncrement big;
  big.anchor_id = 4;
  big.displacement = {1.0, 0.0};
  big.covariance = 1e-6 * Eigen::Matrix2d::Identity();
  ASSERT_EQ(p.on_odometry(big), "");
  big.anchor_id = 3;
  big.displacement = {0.0, 1.0};
  ASSERT_EQ(p.on_odometry(big), "");
  auto moved = exact_square();
  moved[3].position = {1, 6, 0};
  moved[2].position = {8, 7, 0};
  for (auto& a : moved) a.covariance = 1e-6 * Eigen::Matrix3d::Identity();
  ASSERT_EQ(p.on_calibration(moved), "");
  ASSERT_TRUE(p.heading_known());
  EXPECT_NEAR(p.heading_rad(), 0.0, 0.01);
  // Now steps of 0.01 m sigma per axis, no displacement: sigma_k = sqrt(1e-6 + k 1e-4).
  OdometryIncrement step;
  step.anchor_id = 4;
  step.covariance = 1e-4 * Eigen::Matrix2d::Identity();
  int fired = 0;
  for (int k = 1; k <= 40 && !fired; ++k) {
    ASSERT_EQ(p.on_odometry(step), "");
    if (p.recalibration_due()) fired = k;
  }
  EXPECT_EQ(fired, 25);  // sqrt(1e-6 + 25e-4) = 0.05001 > 0.05 > sqrt(1e-6 + 24e-4)
}

}  // namespace
}  // namespace uwb::propagation
