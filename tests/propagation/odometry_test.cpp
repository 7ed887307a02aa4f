// Increments from consecutive nav_msgs/Odometry poses.
#include <uwb/propagation/odometry.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace uwb::propagation {
namespace {

OdometryPose pose(double x, double y, double var_x, double var_y) {
  OdometryPose p;
  p.x = x;
  p.y = y;
  p.covariance[0] = var_x;
  p.covariance[7] = var_y;
  p.covariance[35] = 0.1;  // yaw: ignored
  return p;
}

TEST(Odometry, IncrementIsTheDifferenceAndTheCovarianceGrowth) {
  const auto inc = increment_between(7, pose(1.0, 2.0, 0.01, 0.02), pose(1.5, 1.0, 0.03, 0.05), 0.0);
  ASSERT_TRUE(inc);
  EXPECT_EQ(inc->anchor_id, 7);
  EXPECT_NEAR(inc->displacement.x(), 0.5, 1e-12);
  EXPECT_NEAR(inc->displacement.y(), -1.0, 1e-12);
  EXPECT_NEAR(inc->covariance(0, 0), 0.02, 1e-12);
  EXPECT_NEAR(inc->covariance(1, 1), 0.03, 1e-12);
  EXPECT_NEAR(inc->covariance(0, 1), 0.0, 1e-12);
}

TEST(Odometry, ConstantOrShrinkingCovarianceIsFloored) {
  const auto inc = increment_between(1, pose(0, 0, 0.05, 0.05), pose(0.1, 0, 0.01, 0.05), 0.02);
  ASSERT_TRUE(inc);
  EXPECT_NEAR(inc->covariance(0, 0), 0.0004, 1e-12);
  EXPECT_NEAR(inc->covariance(1, 1), 0.0004, 1e-12);
}

TEST(Odometry, RefusesNonFiniteInput) {
  std::string why;
  EXPECT_FALSE(increment_between(1, pose(std::nan(""), 0, 0, 0), pose(0, 0, 0, 0), 0.0, &why));
  EXPECT_NE(why, "");
  why.clear();
  EXPECT_FALSE(increment_between(1, pose(0, 0, 0, 0), pose(0, 0, INFINITY, 0), 0.0, &why));
  EXPECT_NE(why, "");
  why.clear();
  EXPECT_FALSE(increment_between(1, pose(0, 0, 0, 0), pose(0, 0, 0, 0), -1.0, &why));
  EXPECT_NE(why, "");
}

}  // namespace
}  // namespace uwb::propagation
