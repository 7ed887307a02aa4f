// The fix covariance: z row/col zero in 2-D, inflated by anchor covariance, consistent with the
// actual errors (mean NEES = dimension) and equal to the CRLB at the truth.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cstdio>

#include "scenarios.hpp"
#include "uwb/localization/crlb.hpp"
#include "uwb/localization/localizer.hpp"

namespace uwb::localization {
namespace {

TEST(Covariance, TwoDimensionalFixSitsAtTheTagHeight) {
  Options o;
  o.dimensions = 2;
  o.tag_height = 0.85;
  const Localizer localizer(o);
  auto ranges = test::exact_ranges(test::anchor_layout(4, 2), {3.0, 7.0, 0.85}, 0.05);
  ranges[0].distance_m += 0.03;
  ranges[2].distance_m -= 0.02;
  const Fix fix = localizer.solve(ranges);
  ASSERT_TRUE(fix.ok) << fix.reason;
  EXPECT_EQ(fix.position.z(), 0.85);
  EXPECT_EQ(fix.covariance.row(2).squaredNorm(), 0.0);
  EXPECT_EQ(fix.covariance.col(2).squaredNorm(), 0.0);
  const Eigen::Matrix2d xy = fix.covariance.topLeftCorner<2, 2>();
  EXPECT_EQ(Eigen::LLT<Eigen::Matrix2d>(xy).info(), Eigen::Success);
  EXPECT_EQ(fix.dof, 2);
  EXPECT_NEAR((fix.position.head<2>() - Eigen::Vector2d(3.0, 7.0)).norm(), 0.0, 0.1);
  EXPECT_GT(fix.residual_rms, 0.0);
}

TEST(Covariance, ExactRangesGiveTheTruthAndTheBound) {
  for (int dims : {2, 3}) {
    Options o;
    o.dimensions = dims;
    o.tag_height = 1.0;
    const Eigen::Vector3d tag(2.5, 6.0, dims == 3 ? 1.7 : 1.0);
    const auto ranges = test::exact_ranges(test::anchor_layout(8, dims), tag, 0.05);
    const Fix fix = Localizer(o).solve(ranges);
    ASSERT_TRUE(fix.ok) << fix.reason;
    EXPECT_LT((fix.position - tag).norm(), 1e-9);
    EXPECT_LT(fix.residual_rms, 1e-9);
    const Crlb bound = crlb(tag, ranges, o);
    ASSERT_TRUE(bound.ok);
    EXPECT_LT((fix.covariance - bound.covariance).norm(), 1e-9 * bound.trace);
  }
}

TEST(Covariance, UnknownStddevUsesTheConfiguredDefault) {
  Options o;
  o.default_range_stddev_m = 0.2;
  const Eigen::Vector3d tag(4, 4, 1.5);
  auto unknown = test::exact_ranges(test::anchor_layout(8, 3), tag, 0.0);
  auto stated = test::exact_ranges(test::anchor_layout(8, 3), tag, 0.2);
  const Fix a = Localizer(o).solve(unknown);
  const Fix b = Localizer(o).solve(stated);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_LT((a.covariance - b.covariance).norm(), 1e-12);
  auto tighter = test::exact_ranges(test::anchor_layout(8, 3), tag, 0.05);
  EXPECT_NEAR(Localizer(o).solve(tighter).covariance.trace() * 16.0, b.covariance.trace(), 1e-9);
}

TEST(Covariance, AnchorCovarianceInflatesTheFixCovariance) {
  for (int dims : {2, 3}) {
    Options o;
    o.dimensions = dims;
    o.tag_height = 1.0;
    const Localizer localizer(o);
    const Eigen::Vector3d tag(3.0, 6.0, dims == 3 ? 1.4 : 1.0);
    const auto exact = test::exact_ranges(test::anchor_layout(8, dims), tag, 0.05);
    auto uncertain = exact;
    for (auto& r : uncertain) r.anchor_covariance = Eigen::Vector3d(0.01, 0.04, 0.02).asDiagonal();
    const Fix plain = localizer.solve(exact);
    const Fix inflated = localizer.solve(uncertain);
    ASSERT_TRUE(plain.ok && inflated.ok);
    EXPECT_GT(inflated.covariance.trace(), 2.0 * plain.covariance.trace());
    // Every direction grows: the difference is positive semi-definite.
    const Eigen::Matrix3d diff = inflated.covariance - plain.covariance;
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(diff).eigenvalues().minCoeff(),
              -1e-12);
    // And it is the bound with the projected anchor variances.
    const Crlb bound = crlb(tag, uncertain, o);
    EXPECT_LT((inflated.covariance - bound.covariance).norm(), 1e-9);
  }
}

// Anchors misplaced by N(0, Sigma_anchor) (as a calibrated map is), ranges with sigma = 5 cm:
// the reported covariance must match the actual error, mean NEES = dimensions.
struct NeesCase {
  int dimensions;
  bool anchor_noise;
};

class Nees : public testing::TestWithParam<NeesCase> {};

TEST_P(Nees, MeanNeesEqualsTheDimension) {
  const NeesCase c = GetParam();
  constexpr int kTrials = 10000;
  Options o;
  o.dimensions = c.dimensions;
  o.tag_height = 1.0;
  const Localizer localizer(o);
  const auto anchors = test::anchor_layout(8, c.dimensions);
  const Eigen::Matrix3d anchor_cov =
      c.anchor_noise ? Eigen::Matrix3d(Eigen::Vector3d(0.04, 0.02, 0.05).asDiagonal())
                     : Eigen::Matrix3d::Zero();
  const Eigen::Matrix3d anchor_sqrt = anchor_cov.llt().matrixL();
  std::mt19937_64 rng(31u + 2u * c.dimensions + (c.anchor_noise ? 1u : 0u));
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> coordinate(1.0, 9.0);
  double sum_nees = 0.0;
  int given = 0;
  for (int k = 0; k < kTrials; ++k) {
    const Eigen::Vector3d tag(coordinate(rng), coordinate(rng),
                              c.dimensions == 3 ? 1.0 + 0.1 * coordinate(rng) : 1.0);
    std::vector<AnchorRange> ranges = test::exact_ranges(anchors, tag, 0.05);
    for (auto& r : ranges) {
      r.distance_m += 0.05 * normal(rng);
      const Eigen::Vector3d z(normal(rng), normal(rng), normal(rng));
      if (c.anchor_noise) r.anchor_position += anchor_sqrt * z;  // the map's error
      r.anchor_covariance = anchor_cov;
    }
    const Fix fix = localizer.solve(ranges);
    if (!fix.ok) {
      // Only an honest refusal: with anchors this uncertain, a tag near the corner can have two
      // consistent minima (seen: 4 in 10 000, the truth between them).
      EXPECT_EQ(fix.status, FixStatus::kAmbiguous) << fix.reason;
      continue;
    }
    ++given;
    const Eigen::Vector3d e = fix.position - tag;
    if (c.dimensions == 2) {
      const Eigen::Matrix2d cov = fix.covariance.topLeftCorner<2, 2>();
      sum_nees += e.head<2>().dot(cov.inverse() * e.head<2>());
    } else {
      sum_nees += e.dot(fix.covariance.inverse() * e);
    }
  }
  const double mean = sum_nees / given;
  std::printf("[nees] %dD anchor noise %s: mean NEES %.3f (dimension %d), %d fixes\n", c.dimensions,
              c.anchor_noise ? "yes" : "no ", mean, c.dimensions, given);
  EXPECT_GE(given, kTrials - kTrials / 1000);
  EXPECT_NEAR(mean, c.dimensions, 0.08 * c.dimensions);
}

INSTANTIATE_TEST_SUITE_P(MonteCarlo, Nees,
                         testing::Values(NeesCase{2, false}, NeesCase{2, true}, NeesCase{3, false},
                                         NeesCase{3, true}));

TEST(Crlb, SymmetricSquareCentreHasTheAnalyticBound) {
  // Four anchors at the corners, tag in the centre at their height: FIM = (2 / sigma^2) I_2.
  Options o;
  o.dimensions = 2;
  o.tag_height = 2.0;
  std::vector<Eigen::Vector3d> anchors = {{0, 0, 2}, {10, 0, 2}, {10, 10, 2}, {0, 10, 2}};
  const auto ranges = test::exact_ranges(anchors, {5, 5, 2}, 0.05);
  const Crlb bound = crlb(Eigen::Vector3d(5, 5, 99), ranges, o);  // z replaced by tag_height
  ASSERT_TRUE(bound.ok);
  EXPECT_NEAR(bound.trace, 0.05 * 0.05, 1e-15);
  EXPECT_NEAR(bound.covariance(0, 0), 0.05 * 0.05 / 2.0, 1e-15);
  EXPECT_EQ(bound.covariance(2, 2), 0.0);
}

TEST(Crlb, SingularGeometryHasNoFiniteBound) {
  Options o;
  std::vector<Eigen::Vector3d> anchors = {{0, 0, 2}, {10, 0, 2}, {10, 10, 2}, {0, 10, 2}};
  const auto ranges = test::exact_ranges(anchors, {5, 5, 2}, 0.05);  // tag in the anchors' plane
  const Crlb bound = crlb(Eigen::Vector3d(5, 5, 2), ranges, o);
  EXPECT_FALSE(bound.ok);
  EXPECT_TRUE(std::isinf(bound.trace));
}

}  // namespace
}  // namespace uwb::localization
