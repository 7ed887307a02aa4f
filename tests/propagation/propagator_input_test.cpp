// Bad input is refused with a reason and leaves the state unchanged.
#include <uwb/propagation/anchor_propagator.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace uwb::propagation {
namespace {

std::vector<AnchorState> square() {
  return {{1, {0, 0, 0}, Eigen::Matrix3d::Zero()},
          {2, {8, 0, 0}, Eigen::Matrix3d::Zero()},
          {3, {8, 6, 0}, Eigen::Matrix3d::Zero()}};
}

TEST(PropagatorInput, BadOptionsThrowWithTheReason) {
  PropagatorOptions o;
  o.trigger_sigma_m = 0.0;
  EXPECT_NE(validate(o), "");
  EXPECT_THROW(AnchorPropagator{o}, std::invalid_argument);
  o = {};
  o.scale_sigma = -1.0;
  EXPECT_NE(validate(o), "");
  o = {};
  o.heading_drift_sigma_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validate(o), "");
  EXPECT_EQ(validate(PropagatorOptions{}), "");
}

TEST(PropagatorInput, RefusesBadMaps) {
  AnchorPropagator p;
  auto two = square();
  two.pop_back();
  EXPECT_NE(p.on_calibration(two), "");
  auto dup = square();
  dup[2].id = 1;
  EXPECT_NE(p.on_calibration(dup), "");
  auto collinear = square();
  collinear[2].position = {4, 0, 0};
  EXPECT_NE(p.on_calibration(collinear), "");
  auto nan = square();
  nan[1].position.x() = std::nan("");
  EXPECT_NE(p.on_calibration(nan), "");
  auto negative = square();
  negative[1].covariance(0, 0) = -1.0;
  EXPECT_NE(p.on_calibration(negative), "");
  EXPECT_FALSE(p.has_map());
  EXPECT_EQ(p.on_calibration(square()), "");
  EXPECT_TRUE(p.has_map());
}

TEST(PropagatorInput, RefusesBadOdometry) {
  AnchorPropagator p;
  OdometryIncrement inc;
  inc.anchor_id = 1;
  inc.displacement = {0.1, 0.0};
  EXPECT_NE(p.on_odometry(inc), "");  // no map yet
  ASSERT_EQ(p.on_calibration(square()), "");
  inc.anchor_id = 9;
  EXPECT_NE(p.on_odometry(inc), "");
  inc.anchor_id = 3;
  inc.displacement.x() = std::numeric_limits<double>::infinity();
  EXPECT_NE(p.on_odometry(inc), "");
  inc.displacement = {0.1, 0.0};
  inc.covariance << 1.0, 0.5, 0.0, 1.0;  // not symmetric
  EXPECT_NE(p.on_odometry(inc), "");
  inc.covariance << -1.0, 0.0, 0.0, 1.0;  // not PSD
  EXPECT_NE(p.on_odometry(inc), "");
  EXPECT_EQ(p.displacements()[2].norm(), 0.0);
  inc.covariance.setZero();
  EXPECT_EQ(p.on_odometry(inc), "");
  EXPECT_NEAR(p.displacements()[2].x(), 0.1, 1e-12);
}

}  // namespace
}  // namespace uwb::propagation
