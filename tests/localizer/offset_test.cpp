// Range corrections: the map's per-anchor offsets, the systematic floor of range_model, and the
// tag's own offset estimated with the position under a Gaussian prior (profiled out of the
// Gauss-Newton cost), with its marginal variance and the matching Cramér-Rao bound.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cstdio>

#include "scenarios.hpp"
#include "uwb/localization/crlb.hpp"
#include "uwb/localization/localizer.hpp"

namespace uwb::localization {
namespace {

Options planar() {
  Options o;
  o.dimensions = 2;
  o.tag_height = 1.0;
  return o;
}

TEST(RangeCorrections, MapOffsetsAreSubtractedAndTheirVarianceAdded) {
  const Eigen::Vector3d tag(3.0, 6.5, 1.0);
  const auto exact = test::exact_ranges(test::anchor_layout(8, 2), tag, 0.05);
  auto shifted = exact;
  for (std::size_t i = 0; i < shifted.size(); ++i) {
    shifted[i].range_offset_m = 0.05 + 0.03 * static_cast<double>(i);
    shifted[i].distance_m += shifted[i].range_offset_m;
    shifted[i].range_offset_variance_m2 = 0.05 * 0.05 * 3.0;  // range variance x 4 in total
  }
  const Localizer localizer(planar());
  const Fix plain = localizer.solve(exact);
  const Fix corrected = localizer.solve(shifted);
  ASSERT_TRUE(plain.ok && corrected.ok);
  EXPECT_LT((corrected.position - tag).norm(), 1e-9);
  EXPECT_NEAR(corrected.covariance.trace(), 4.0 * plain.covariance.trace(), 1e-12);
}

TEST(RangeCorrections, SystematicFloorAddsToTheStatedVariance) {
  Options o = planar();
  o.systematic_sigma_m = 0.07;
  const Eigen::Vector3d tag(4.0, 3.0, 1.0);
  const auto stated = test::exact_ranges(test::anchor_layout(8, 2), tag, 0.024);
  const auto combined = test::exact_ranges(test::anchor_layout(8, 2), tag, std::hypot(0.024, 0.07));
  const Fix a = Localizer(o).solve(stated);
  const Fix b = Localizer(planar()).solve(combined);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_LT((a.covariance - b.covariance).norm(), 1e-12);
  Options bad = planar();
  bad.systematic_sigma_m = -0.1;
  EXPECT_NE(validate_options(bad), nullptr);
}

TEST(TagOffset, KnownOffsetCorrectsEveryRange) {
  const Eigen::Vector3d tag(2.0, 7.0, 1.0);
  auto ranges = test::exact_ranges(test::anchor_layout(4, 2), tag, 0.05);
  for (auto& r : ranges) r.distance_m += 0.17;
  const Fix fix = Localizer(planar()).solve(ranges, OffsetPrior{0.17, 0.0});
  ASSERT_TRUE(fix.ok);
  EXPECT_LT((fix.position - tag).norm(), 1e-9);
  EXPECT_EQ(fix.offset_m, 0.17);
  EXPECT_EQ(fix.offset_variance_m2, 0.0);
}

TEST(TagOffset, EstimatedWithThePositionAndTheBoundAgrees) {
  for (int dims : {2, 3}) {
    Options o = planar();
    o.dimensions = dims;
    const Eigen::Vector3d tag(2.5, 6.0, dims == 3 ? 1.7 : 1.0);
    auto ranges = test::exact_ranges(test::anchor_layout(8, dims), tag, 0.05);
    for (auto& r : ranges) r.distance_m += 0.2;
    // A prior far wider than the data: the exact ranges give back the truth and b = 0.2.
    const Fix fix = Localizer(o).solve(ranges, OffsetPrior{0.0, 1e4});
    ASSERT_TRUE(fix.ok) << fix.reason;
    EXPECT_LT((fix.position - tag).norm(), 1e-6);
    EXPECT_NEAR(fix.offset_m, 0.2, 1e-6);
    EXPECT_GT(fix.offset_variance_m2, 0.0);
    const Crlb bound = crlb(tag, ranges, o, 1e4);
    ASSERT_TRUE(bound.ok);
    // The covariance is taken a step of < 0.01 sigma before the end (gauss_newton.hpp).
    EXPECT_LT((fix.covariance - bound.covariance).norm(), 1e-4 * bound.trace);
    // The offset costs information: the bound with b unknown is above the bound with b known.
    EXPECT_GT(bound.trace, crlb(tag, ranges, o).trace);
  }
}

TEST(TagOffset, WithoutASpareRangeThePriorCarriesTheOffset) {
  // 3 anchors in 2-D: x, y and b fit the ranges with nothing left to check b; the prior keeps
  // the fit a proper one (the same as weighting by an error common to all ranges, variance P),
  // so the covariance still covers b drawn from that prior (mean NEES = 2). The tracker does not
  // learn from such an update (TagOffsetTracker::update wants dimensions + 2 ranges).
  const Eigen::Vector3d tag(3.0, 4.0, 1.0);
  const Localizer localizer(planar());
  // Monte Carlo: the widened covariance covers b drawn from that prior.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> offset(0.0, 0.15), noise(0.0, 0.05);
  const auto exact = test::exact_ranges(test::anchor_layout(4, 2), tag, 0.05);
  double nees = 0.0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    auto r3 = exact;
    r3.pop_back();
    const double b = offset(rng);
    for (auto& r : r3) r.distance_m += b + noise(rng);
    const Fix f = localizer.solve(r3, OffsetPrior{0.0, 0.15 * 0.15});
    ASSERT_TRUE(f.ok);
    const Eigen::Vector2d e = (f.position - tag).head<2>();
    nees += e.dot(f.covariance.topLeftCorner<2, 2>().inverse() * e) / n;
  }
  std::printf("[offset] 3 anchors in 2-D, b ~ N(0, 0.15^2): mean NEES %.3f\n", nees);
  EXPECT_NEAR(nees, 2.0, 0.25);
}

TEST(TagOffset, BadPriorIsRefusedAndTwoAnchorsStillGiveNoFix) {
  const auto ranges = test::exact_ranges(test::anchor_layout(4, 2), {3.0, 4.0, 1.0}, 0.05);
  const Localizer localizer(planar());
  EXPECT_EQ(localizer.solve(ranges, OffsetPrior{NAN, 0.01}).status, FixStatus::kInvalidOptions);
  EXPECT_EQ(localizer.solve(ranges, OffsetPrior{0.0, -1.0}).status, FixStatus::kInvalidOptions);
  const std::vector<AnchorRange> two(ranges.begin(), ranges.begin() + 2);
  EXPECT_EQ(localizer.solve(two, OffsetPrior{0.0, 0.0225}).status, FixStatus::kTooFewAnchors);
}

TEST(HeightPrior, CoplanarAnchorsIn3DGiveAFixWithTheBound) {
  // Anchors in one plane: without a prior z is unobservable; with z ~ N(1.0, 0.3^2) the fix is
  // the truth for exact ranges, its covariance the bound, and z's sigma below the prior's.
  std::vector<Eigen::Vector3d> anchors;
  for (const auto& a : test::anchor_layout(8, 2)) anchors.emplace_back(a.x(), a.y(), 2.0);
  const Eigen::Vector3d tag(3.0, 6.0, 1.0);
  auto ranges = test::exact_ranges(anchors, tag, 0.05);
  Options o;
  o.dimensions = 3;
  EXPECT_EQ(Localizer(o).solve(ranges).status, FixStatus::kUnobservable);
  o.tag_height = 1.0;
  o.height_prior_sigma_m = 0.3;
  const Fix fix = Localizer(o).solve(ranges, OffsetPrior{0.0, 0.15 * 0.15});
  ASSERT_TRUE(fix.ok) << fix.reason;
  EXPECT_LT((fix.position - tag).norm(), 1e-6);
  EXPECT_EQ(fix.dof, 8 - 3 + 1);  // the prior counts as a measurement
  EXPECT_LT(fix.covariance(2, 2), 0.3 * 0.3);
  const Crlb bound = crlb(tag, ranges, o, 0.15 * 0.15);
  ASSERT_TRUE(bound.ok);
  EXPECT_LT((fix.covariance - bound.covariance).norm(), 1e-4 * bound.trace);
  o.height_prior_sigma_m = -1.0;
  EXPECT_NE(validate_options(o), nullptr);
}

}  // namespace
}  // namespace uwb::localization
