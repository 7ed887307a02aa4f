// The closed-form moments of a rotation by a Gaussian angle against sampling.
#include <uwb/propagation/rotation_moments.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace uwb::propagation {
namespace {

TEST(RotationMoments, MatchSampling) {
  std::mt19937_64 rng(5);
  const double mean = 0.7, sigma = 0.5;
  std::normal_distribution<double> angle(mean, sigma);
  Eigen::Matrix2d m;
  m << 0.3, -0.2, 0.5, 0.1;
  Eigen::Matrix2d er = Eigen::Matrix2d::Zero(), erm = Eigen::Matrix2d::Zero();
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix2d r = rotation(angle(rng));
    er += r;
    erm += r * m * r.transpose();
  }
  er /= n;
  erm /= n;
  EXPECT_LT((er - expected_rotation(mean, sigma * sigma)).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT((erm - expected_rotated(m, mean, sigma * sigma)).cwiseAbs().maxCoeff(), 0.01);
}

TEST(RotationMoments, UnknownHeadingIsACircle) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(expected_rotation(1.0, inf).norm(), 0.0);
  const Eigen::Vector2d d(3.0, 4.0);
  const Eigen::Matrix2d c = expected_rotated(d * d.transpose(), 0.3, inf);
  EXPECT_NEAR(c(0, 0), 12.5, 1e-12);
  EXPECT_NEAR(c(1, 1), 12.5, 1e-12);
  EXPECT_NEAR(c(0, 1), 0.0, 1e-12);
}

TEST(RotationMoments, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(0.5 - 4 * M_PI), 0.5, 1e-12);
}

}  // namespace
}  // namespace uwb::propagation
