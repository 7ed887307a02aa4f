// Options::refuse_ambiguous = false: where the default refuses (mirror image, unnameable outlier)
// a fix is given anyway, flagged ambiguous, with a covariance widened to cover the alternatives.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cstdio>

#include "scenarios.hpp"
#include "uwb/localization/localizer.hpp"

namespace uwb::localization {
namespace {

// Anchors within +-2 cm of one height, tag 1.5 m below them: z's sign is ambiguous in 3-D.
TEST(Ambiguity, MirrorImageIsCoveredByTheCovariance) {
  Options o;
  o.refuse_ambiguous = false;
  const Localizer lenient(o);
  const Localizer strict{Options{}};
  std::vector<Eigen::Vector3d> anchors = test::anchor_layout(8, 2);
  const double jitter[] = {0.0, 0.02, -0.01, 0.015, -0.02, 0.01, 0.005, -0.015};
  for (std::size_t i = 0; i < anchors.size(); ++i) anchors[i].z() = 2.5 + jitter[i];
  const Eigen::Vector3d tag(4, 3, 1.0);
  auto ranges = test::exact_ranges(anchors, tag, 0.05);
  std::vector<double> truth;
  for (const auto& r : ranges) truth.push_back(r.distance_m);
  std::mt19937_64 rng(8);
  constexpr int kTrials = 2000;
  int refused_by_default = 0, flagged = 0, overconfident = 0;
  for (int k = 0; k < kTrials; ++k) {
    test::add_noise(ranges, truth, 0.05, rng);
    const Fix fix = lenient.solve(ranges);
    ASSERT_TRUE(fix.ok) << fix.reason;
    const Fix refused = strict.solve(ranges);
    refused_by_default += refused.ok ? 0 : 1;
    if (!refused.ok) {
      EXPECT_TRUE(fix.ambiguous);
      ++flagged;
    }
    const Eigen::Vector3d e = fix.position - tag;
    overconfident += e.dot(fix.covariance.inverse() * e) > 16.27 ? 1 : 0;  // chi2(3) at 1e-3
  }
  std::printf(
      "[ambiguity] mirror: refused by default %d of %d; lenient: flagged %d, NEES above "
      "the 1e-3 quantile %d\n",
      refused_by_default, kTrials, flagged, overconfident);
  EXPECT_GT(refused_by_default, kTrials / 2);
  // A mixture is not Gaussian, but it must not be overconfident often.
  EXPECT_LE(overconfident, kTrials / 50);
}

// 5 anchors in 2-D near a corner: leaving out either of two ranges fits, and leaving out both
// leaves three collinear anchors. Default: refused; lenient: a fix whose covariance covers both.
TEST(Ambiguity, UnnameableOutlierIsCoveredByTheCovariance) {
  Options o;
  o.dimensions = 2;
  o.tag_height = 1.0;
  Options lenient_options = o;
  lenient_options.refuse_ambiguous = false;
  const Localizer strict(o);
  const Localizer lenient(lenient_options);
  const Eigen::Vector3d tag(1.5, 2.0, 1.0);
  const auto anchors = test::anchor_layout(5, 2);
  auto ranges = test::exact_ranges(anchors, tag, 0.05);
  std::vector<double> truth;
  for (const auto& r : ranges) truth.push_back(r.distance_m);
  std::mt19937_64 rng(9);
  int refused = 0, overconfident = 0, trials = 0;
  for (int k = 0; k < 2000; ++k) {
    test::add_noise(ranges, truth, 0.05, rng);
    ranges[3].distance_m += 0.6;
    const Fix a = strict.solve(ranges);
    if (a.ok) continue;
    ++refused;
    EXPECT_EQ(a.status, FixStatus::kAmbiguous);
    const Fix b = lenient.solve(ranges);
    ASSERT_TRUE(b.ok) << b.reason << " strict: " << a.reason;
    EXPECT_TRUE(b.ambiguous);
    ++trials;
    const Eigen::Vector2d e = (b.position - tag).head<2>();
    const Eigen::Matrix2d c = b.covariance.topLeftCorner<2, 2>();
    overconfident += e.dot(c.inverse() * e) > 13.8 ? 1 : 0;  // chi2(2) at 1e-3
  }
  std::printf(
      "[ambiguity] outlier: refused by default %d of 2000; lenient NEES above the 1e-3 "
      "quantile %d\n",
      refused, overconfident);
  EXPECT_GT(refused, 100);
  EXPECT_LE(overconfident, trials / 20);
}

}  // namespace
}  // namespace uwb::localization
