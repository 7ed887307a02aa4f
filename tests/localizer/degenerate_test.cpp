// Bad input and bad geometry: no fix with a reason, or an honest covariance; never a crash and
// never a confident wrong answer.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cstring>
#include <limits>
#include <string>

#include "scenarios.hpp"
#include "uwb/localization/localizer.hpp"

namespace uwb::localization {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Options options_2d() {
  Options o;
  o.dimensions = 2;
  o.tag_height = 1.0;
  return o;
}

double nees(const Fix& fix, const Eigen::Vector3d& truth, int dimensions) {
  const Eigen::Vector3d e = fix.position - truth;
  if (dimensions == 2) {
    const Eigen::Matrix2d c = fix.covariance.topLeftCorner<2, 2>();
    return e.head<2>().dot(c.inverse() * e.head<2>());
  }
  return e.dot(fix.covariance.inverse() * e);
}

TEST(Degenerate, FewerThanThreeAnchorsGiveNoFix) {
  for (int dims : {2, 3}) {
    Options o = options_2d();
    o.dimensions = dims;
    const Localizer localizer(o);
    const auto all = test::exact_ranges(test::anchor_layout(4, dims), {3, 4, 1}, 0.05);
    for (std::size_t n = 0; n < 3; ++n) {
      const std::vector<AnchorRange> some(all.begin(), all.begin() + static_cast<long>(n));
      const Fix fix = localizer.solve(some.data(), some.size());
      EXPECT_FALSE(fix.ok);
      EXPECT_EQ(fix.status, FixStatus::kTooFewAnchors) << n << " anchors";
      EXPECT_GT(std::strlen(fix.reason), 0u);
    }
    EXPECT_EQ(localizer.solve(nullptr, 5).status, FixStatus::kTooFewAnchors);
  }
}

TEST(Degenerate, InvalidRangesAreDroppedAndCounted) {
  const Localizer localizer(options_2d());
  const Eigen::Vector3d tag(3.0, 4.0, 1.0);
  auto ranges = test::exact_ranges(test::anchor_layout(8, 2), tag, 0.05);
  ranges[0].distance_m = kNan;
  ranges[1].distance_m = -0.3;
  ranges[2].distance_m = 5000.0;  // above max_range_m
  ranges[3].anchor_position.x() = kInf;
  ranges[4].stddev_m = -0.1;
  const Fix fix = localizer.solve(ranges);
  ASSERT_TRUE(fix.ok) << fix.reason;
  EXPECT_EQ(fix.ranges_dropped, 5);
  EXPECT_EQ(fix.anchors_used, 3);
  EXPECT_LT((fix.position - tag).norm(), 1e-6);

  ranges[5].anchor_covariance(1, 1) = kNan;
  const Fix too_few = localizer.solve(ranges);
  EXPECT_FALSE(too_few.ok);
  EXPECT_EQ(too_few.status, FixStatus::kTooFewAnchors);
  EXPECT_EQ(too_few.ranges_dropped, 6);
}

TEST(Degenerate, ThreeAnchorsIn3DLeaveAMirrorImage) {
  Options o;
  const Localizer localizer(o);
  const auto ranges = test::exact_ranges(test::anchor_layout(4, 3), {3, 4, 1.5}, 0.05);
  const Fix fix = localizer.solve(ranges.data(), 3);
  EXPECT_FALSE(fix.ok);
  EXPECT_EQ(fix.status, FixStatus::kUnobservable);
}

TEST(Degenerate, AnchorsAtOneHeightMakeZUnobservableIn3D) {
  const Localizer localizer{Options{}};
  std::vector<Eigen::Vector3d> anchors = test::anchor_layout(8, 2);
  for (auto& a : anchors) a.z() = 2.5;
  const auto ranges = test::exact_ranges(anchors, {4, 3, 1.0}, 0.05);
  const Fix fix = localizer.solve(ranges);
  EXPECT_FALSE(fix.ok);
  EXPECT_EQ(fix.status, FixStatus::kUnobservable);
  EXPECT_NE(std::string(fix.reason).find("coplanar"), std::string::npos) << fix.reason;

  // The same anchors in 2-D with the tag height known: a good fix.
  Options planar = options_2d();
  const Fix fix2 = Localizer(planar).solve(ranges);
  ASSERT_TRUE(fix2.ok) << fix2.reason;
  EXPECT_LT((fix2.position - Eigen::Vector3d(4, 3, 1.0)).norm(), 1e-6);
}

// Heights within +-2 cm of each other: z is nearly unobservable and mirrored across the anchors'
// plane. Every fix given must be honest (NEES below the 1e-3 chi-square(3) quantile) and most
// must be refused.
TEST(Degenerate, NearlyCoplanarAnchorsAreRefusedOrHonest) {
  const Localizer localizer{Options{}};
  std::vector<Eigen::Vector3d> anchors = test::anchor_layout(8, 2);
  const double jitter[] = {0.0, 0.02, -0.01, 0.015, -0.02, 0.01, 0.005, -0.015};
  for (std::size_t i = 0; i < anchors.size(); ++i) anchors[i].z() = 2.5 + jitter[i];
  std::mt19937_64 rng(5);
  int given = 0, overconfident = 0;
  const std::vector<Eigen::Vector3d> tags = {{4, 3, 1.0}, {7, 8, 0.5}};
  for (const Eigen::Vector3d& tag : tags) {
    auto ranges = test::exact_ranges(anchors, tag, 0.05);
    std::vector<double> truth;
    for (const auto& r : ranges) truth.push_back(r.distance_m);
    for (int k = 0; k < 500; ++k) {
      test::add_noise(ranges, truth, 0.05, rng);
      const Fix fix = localizer.solve(ranges);
      if (!fix.ok) {
        EXPECT_TRUE(fix.status == FixStatus::kAmbiguous || fix.status == FixStatus::kUnobservable)
            << to_string(fix.status);
        continue;
      }
      ++given;
      overconfident += nees(fix, tag, 3) > 16.27 ? 1 : 0;
    }
  }
  EXPECT_LE(given, 100) << "most fixes should be refused as mirror-ambiguous";
  EXPECT_LE(overconfident, 2) << overconfident << " of " << given << " fixes claimed too much";
}

// Tag in the anchors' plane: there is no mirror, but z is weak; the covariance must say so.
TEST(Degenerate, TagInTheAnchorPlaneGetsAnHonestZVariance) {
  const Localizer localizer{Options{}};
  std::vector<Eigen::Vector3d> anchors = test::anchor_layout(8, 2);
  const double jitter[] = {0.3, -0.3, 0.2, -0.2, 0.3, -0.3, 0.2, -0.2};
  for (std::size_t i = 0; i < anchors.size(); ++i) anchors[i].z() = 2.5 + jitter[i];
  const Eigen::Vector3d tag(5, 5, 2.5);
  auto ranges = test::exact_ranges(anchors, tag, 0.05);
  std::vector<double> truth;
  for (const auto& r : ranges) truth.push_back(r.distance_m);
  std::mt19937_64 rng(6);
  int given = 0, overconfident = 0;
  for (int k = 0; k < 500; ++k) {
    test::add_noise(ranges, truth, 0.05, rng);
    const Fix fix = localizer.solve(ranges);
    if (!fix.ok) continue;
    ++given;
    // z far weaker than x and y, as it should be with the tag in the anchors' plane.
    EXPECT_GT(fix.covariance(2, 2), 9.0 * std::max(fix.covariance(0, 0), fix.covariance(1, 1)));
    overconfident += nees(fix, tag, 3) > 16.27 ? 1 : 0;
  }
  EXPECT_GT(given, 0);
  EXPECT_LE(overconfident, given / 50 + 1);
}

TEST(Degenerate, CollinearAnchorsIn2DAreUnobservable) {
  const Localizer localizer(options_2d());
  std::vector<Eigen::Vector3d> anchors;
  for (int i = 0; i < 5; ++i) anchors.emplace_back(2.0 * i, 1.0 * i, 2.5);
  const auto ranges = test::exact_ranges(anchors, {1, 6, 1.0}, 0.05);
  const Fix fix = localizer.solve(ranges);
  EXPECT_FALSE(fix.ok);
  EXPECT_EQ(fix.status, FixStatus::kUnobservable);
  EXPECT_NE(std::string(fix.reason).find("collinear"), std::string::npos) << fix.reason;
}

TEST(Degenerate, NearlyCollinearAnchorsIn2DAreRefusedAsMirrored) {
  const Localizer localizer(options_2d());
  std::vector<Eigen::Vector3d> anchors;
  const double wobble[] = {0.0, 0.01, -0.01, 0.005, 0.0};
  for (int i = 0; i < 5; ++i) anchors.emplace_back(2.0 * i, wobble[i], 2.5);
  const auto ranges = test::exact_ranges(anchors, {3, 4, 1.0}, 0.05);
  const Fix fix = localizer.solve(ranges);
  EXPECT_FALSE(fix.ok);
  EXPECT_EQ(fix.status, FixStatus::kAmbiguous) << fix.reason;
}

TEST(Degenerate, MoreThanMaxAnchorsIsRefusedAndInvalidOnesDoNotCount) {
  const Localizer localizer(options_2d());
  std::vector<Eigen::Vector3d> anchors;
  for (int i = 0; i < kMaxAnchors + 1; ++i) {
    anchors.emplace_back(10.0 * std::cos(0.3 * i), 10.0 * std::sin(0.3 * i), 2.0 + 0.01 * i);
  }
  auto ranges = test::exact_ranges(anchors, {1, 2, 1.0}, 0.05);
  const Fix fix = localizer.solve(ranges);
  EXPECT_FALSE(fix.ok);
  EXPECT_EQ(fix.status, FixStatus::kTooManyAnchors);
  ranges[7].distance_m = kNan;
  const Fix fewer = localizer.solve(ranges);
  ASSERT_TRUE(fewer.ok) << fewer.reason;
  EXPECT_EQ(fewer.anchors_used, kMaxAnchors);
  EXPECT_EQ(fewer.ranges_dropped, 1);
}

TEST(Degenerate, InvalidOptionsAreReportedOnEverySolve) {
  Options bad;
  bad.dimensions = 4;
  EXPECT_NE(validate_options(bad), nullptr);
  const Localizer localizer(bad);
  const auto ranges = test::exact_ranges(test::anchor_layout(4, 3), {3, 4, 1}, 0.05);
  const Fix fix = localizer.solve(ranges);
  EXPECT_FALSE(fix.ok);
  EXPECT_EQ(fix.status, FixStatus::kInvalidOptions);
  EXPECT_STREQ(fix.reason, validate_options(bad));

  Options o;
  EXPECT_EQ(validate_options(o), nullptr);
  o.default_range_stddev_m = 0.0;
  EXPECT_NE(validate_options(o), nullptr);
  o = Options{};
  o.outlier_false_alarm = 1.0;
  EXPECT_NE(validate_options(o), nullptr);
  o = Options{};
  o.outlier_min_anchors = 4;  // 3-D needs 5: one dof must remain after leaving one out
  EXPECT_NE(validate_options(o), nullptr);
  o = Options{};
  o.tag_height = kNan;
  EXPECT_NE(validate_options(o), nullptr);
  o = Options{};
  o.max_iterations = 0;
  EXPECT_NE(validate_options(o), nullptr);
}

TEST(Degenerate, TagOnAnAnchorStillFixes) {
  const Localizer localizer{Options{}};
  const auto anchors = test::anchor_layout(8, 3);
  const auto ranges = test::exact_ranges(anchors, anchors[2], 0.05);
  const Fix fix = localizer.solve(ranges);
  ASSERT_TRUE(fix.ok) << fix.reason;
  EXPECT_LT((fix.position - anchors[2]).norm(), 1e-6);
  EXPECT_TRUE(fix.covariance.allFinite());
}

TEST(Degenerate, FarCoordinatesKeepFullPrecision) {
  const Localizer localizer{Options{}};
  const Eigen::Vector3d offset(3.0e5, -2.0e5, 40.0);
  auto anchors = test::anchor_layout(8, 3);
  for (auto& a : anchors) a += offset;
  const Eigen::Vector3d tag = Eigen::Vector3d(3, 4, 1.5) + offset;
  const auto ranges = test::exact_ranges(anchors, tag, 0.05);
  const Fix fix = localizer.solve(ranges);
  ASSERT_TRUE(fix.ok) << fix.reason;
  EXPECT_LT((fix.position - tag).norm(), 1e-5);
}

TEST(Degenerate, FarOutsideTheHullTheCovarianceGrows) {
  const Localizer localizer(options_2d());
  const auto anchors = test::anchor_layout(4, 2);
  const Fix near = localizer.solve(test::exact_ranges(anchors, {5, 5, 1}, 0.05));
  const Fix far = localizer.solve(test::exact_ranges(anchors, {60, 45, 1}, 0.05));
  ASSERT_TRUE(near.ok);
  ASSERT_TRUE(far.ok) << far.reason;
  EXPECT_GT(far.covariance.trace(), 10.0 * near.covariance.trace());
  EXPECT_LT((far.position - Eigen::Vector3d(60, 45, 1)).norm(), 1e-4);
}

// Random garbage (NaN, inf, 1e300, zeros, duplicates, wild stddevs) must never crash, and a fix
// that is given must be finite.
TEST(Degenerate, RandomGarbageNeverCrashesOrGivesNonFiniteFixes) {
  std::mt19937_64 rng(1234);
  std::uniform_int_distribution<int> count(0, 40);
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_real_distribution<double> coordinate(-20.0, 20.0);
  const auto wild = [&](double ordinary) {
    switch (kind(rng)) {
      case 0:
        return kNan;
      case 1:
        return kInf;
      case 2:
        return 1e300;
      case 3:
        return 0.0;
      case 4:
        return -ordinary;
      default:
        return ordinary;
    }
  };
  for (int dims : {2, 3}) {
    Options o;
    o.dimensions = dims;
    o.refuse_ambiguous = dims == 2;
    const Localizer localizer(o);
    int given = 0;
    for (int trial = 0; trial < 5000; ++trial) {
      std::vector<AnchorRange> ranges(static_cast<std::size_t>(count(rng)));
      for (auto& r : ranges) {
        r.anchor_position = {wild(coordinate(rng)), wild(coordinate(rng)), wild(coordinate(rng))};
        if (kind(rng) == 0 && &r != &ranges.front())
          r.anchor_position = ranges.front().anchor_position;
        r.distance_m = wild(std::fabs(coordinate(rng)));
        r.stddev_m = wild(0.05);
        if (kind(rng) == 1) r.anchor_covariance = Eigen::Matrix3d::Identity() * wild(0.01);
      }
      const Fix fix = localizer.solve(ranges);
      ASSERT_NE(fix.reason, nullptr);
      if (!fix.ok) continue;
      ++given;
      EXPECT_TRUE(fix.position.allFinite());
      EXPECT_TRUE(fix.covariance.allFinite());
      EXPECT_GE(fix.anchors_used, dims + 1);
    }
    EXPECT_GT(given, 0);
  }
}

}  // namespace
}  // namespace uwb::localization
