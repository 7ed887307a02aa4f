// The 2-sigma ellipsoid of a position covariance: diameters and axes that give the covariance back.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "uwb/viz/covariance_ellipsoid.hpp"

namespace uwb::viz {
namespace {

// R diag((d / (2 sigmas))^2) R^T: the covariance the ellipsoid stands for.
Eigen::Matrix3d covariance_of(const Ellipsoid& e, double sigmas) {
  const Eigen::Matrix3d r = e.orientation.toRotationMatrix();
  const Eigen::Vector3d half_axes_sigma = e.diameters / (2.0 * sigmas);
  return r * half_axes_sigma.cwiseProduct(half_axes_sigma).asDiagonal() * r.transpose();
}

TEST(CovarianceEllipsoid, DiagonalCovarianceGivesTwiceTwoSigmaAlongTheAxes) {
  const Eigen::Matrix3d c = Eigen::Vector3d(0.04, 0.01, 0.0025).asDiagonal();
  const auto e = covariance_ellipsoid(c, 2.0);
  ASSERT_TRUE(e.has_value());
  // Smallest eigenvalue first: sigma 0.05, 0.1, 0.2 m -> diameters 4 sigma.
  EXPECT_NEAR(e->diameters[0], 0.2, 1e-12);
  EXPECT_NEAR(e->diameters[1], 0.4, 1e-12);
  EXPECT_NEAR(e->diameters[2], 0.8, 1e-12);
  EXPECT_NEAR(e->orientation.norm(), 1.0, 1e-12);
  EXPECT_TRUE(covariance_of(*e, 2.0).isApprox(c, 1e-9));
}

TEST(CovarianceEllipsoid, RotatedCovarianceComesBackFromItsAxes) {
  const Eigen::Matrix3d r0 = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(-0.3, Eigen::Vector3d(1.0, 1.0, 0.0).normalized()))
                                 .toRotationMatrix();
  const Eigen::Matrix3d c = r0 * Eigen::Vector3d(0.09, 0.02, 0.005).asDiagonal() * r0.transpose();
  const auto e = covariance_ellipsoid(c, 2.0);
  ASSERT_TRUE(e.has_value());
  EXPECT_TRUE(covariance_of(*e, 2.0).isApprox(c, 1e-9)) << covariance_of(*e, 2.0) << "\nvs\n" << c;
  const Eigen::Matrix3d r = e->orientation.toRotationMatrix();
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12) << "a rotation, not a reflection";
  // The largest axis along the largest eigenvector of the original.
  EXPECT_NEAR(std::abs(r.col(2).dot(r0.col(0))), 1.0, 1e-9);
  EXPECT_NEAR(e->diameters[2], 4.0 * 0.3, 1e-9);
}

TEST(CovarianceEllipsoid, PinnedCoordinatesAndRoundingGetTheMinimumDiameter) {
  // The gauge's origin anchor: all zero. A planar anchor: no z variance, a rounding -1e-18.
  const auto zero = covariance_ellipsoid(Eigen::Matrix3d::Zero(), 2.0);
  ASSERT_TRUE(zero.has_value());
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(zero->diameters[i], kMinEllipsoidDiameterM);
  EXPECT_NEAR(zero->orientation.norm(), 1.0, 1e-12);
  Eigen::Matrix3d planar = Eigen::Matrix3d::Zero();
  planar(0, 0) = 0.01;
  planar(1, 1) = 0.0004;
  planar(2, 2) = -1e-18;
  const auto e = covariance_ellipsoid(planar, 2.0);
  ASSERT_TRUE(e.has_value());
  EXPECT_DOUBLE_EQ(e->diameters[0], kMinEllipsoidDiameterM);
  EXPECT_NEAR(e->diameters[1], 4.0 * 0.02, 1e-12);
  EXPECT_NEAR(e->diameters[2], 4.0 * 0.1, 1e-12);
  // The flat axis is z.
  EXPECT_NEAR(std::abs(e->orientation.toRotationMatrix().col(0).z()), 1.0, 1e-12);
}

TEST(CovarianceEllipsoid, AsymmetricInputIsSymmetrisedAndNonFiniteRefused) {
  Eigen::Matrix3d c = Eigen::Vector3d(0.04, 0.01, 0.0025).asDiagonal();
  c(0, 1) = 0.004;  // c(1, 0) stays 0: the mean, 0.002, is what counts
  Eigen::Matrix3d symmetric = c;
  symmetric(0, 1) = symmetric(1, 0) = 0.002;
  const auto e = covariance_ellipsoid(c, 2.0);
  ASSERT_TRUE(e.has_value());
  EXPECT_TRUE(covariance_of(*e, 2.0).isApprox(symmetric, 1e-9));
  c(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(covariance_ellipsoid(c, 2.0).has_value());
  EXPECT_FALSE(covariance_ellipsoid(Eigen::Matrix3d::Identity(), std::numeric_limits<double>::infinity()).has_value());
}

}  // namespace
}  // namespace uwb::viz
