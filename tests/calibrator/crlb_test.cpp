// The Cramer-Rao bound against a hand-checked figure and its basic invariances.
#include "range_simulation.hpp"
#include "uwb/calibration/crlb.hpp"
#include "uwb/calibration/map_frame.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

namespace uwb::calibration {
namespace {

std::vector<RangeSigma> one_range_per_pair(const std::vector<AnchorSpec>& a, double sigma) {
  std::vector<RangeSigma> r;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = i + 1; j < a.size(); ++j) r.push_back({a[i].id, a[j].id, sigma});
  return r;
}

// What `make demo` can reach from one round (issue #25's goal: anchors <= 0.12 m mean): its 4 robots
// start on an 8 m x 6 m rectangle; each range errs by both devices' offsets (dwm1001: 0.055 m SD
// each, the demo's range_offset being one common value) and the pair's own 0.07 m, 0.105 m in all,
// with no bias estimated. One round of 6 pairs for 5 coordinates bounds the mean error of the
// anchors the report counts (2-4) at about 0.12 m (the mean norm of a 2-D Gaussian being about
// 0.89 of its RMS) before NLOS pairs and the robots' motion between a round and its scoring.
TEST(Crlb, TheDemosRoundIsBoundedAtAbout12cm) {
  const auto anchors = sim::anchor_specs(4);
  const std::vector<Eigen::Vector3d> start = {{0, 0, 0.3}, {8, 0, 0.3}, {8, 6, 0.3}, {0, 6, 0.3}};
  const CrlbResult c = crlb(anchors, start, one_range_per_pair(anchors, std::hypot(0.07, 0.055 * std::sqrt(2.0))), 2);
  ASSERT_TRUE(c.ok) << c.reason;
  double mean = 0.0;
  for (std::size_t i = 1; i < 4; ++i) mean += 0.886 * std::sqrt(c.covariance[i].trace()) / 3.0;
  std::printf("[crlb] make demo's round: anchors 2-4 mean error >= %.3f m (RMS per anchor %.3f m)\n", mean,
              c.rms_per_anchor_m);
  EXPECT_GT(mean, 0.11);
}

TEST(Crlb, TenMetreSquareMatchesFieldNotes) {
  // The reference figure, worked out outside this code: 4 anchors on a 10 m square, sigma 5 cm:
  // about 0.064 m per anchor in the paper's gauge.
  const auto anchors = sim::anchor_specs(4);
  const auto truth = sim::square_layout(4, 10.0);
  const CrlbResult c = crlb(anchors, truth, one_range_per_pair(anchors, 0.05), 2);
  ASSERT_TRUE(c.ok) << c.reason;
  EXPECT_NEAR(c.rms_per_anchor_m, 0.064, 0.002);
  // Gauge-fixed coordinates carry no variance: anchor 0 entirely, anchor 1 in y, z everywhere.
  EXPECT_EQ(c.covariance[0].norm(), 0.0);
  EXPECT_EQ(c.covariance[1](1, 1), 0.0);
  EXPECT_GT(c.covariance[1](0, 0), 0.0);
  for (const auto& m : c.covariance) EXPECT_EQ(m(2, 2), 0.0);
}

TEST(Crlb, ScalesWithSigmaSquaredAndIgnoresTheInputFrame) {
  const auto anchors = sim::anchor_specs(5);
  std::mt19937 rng(3);
  auto truth = sim::random_layout(5, 20.0, rng);
  const CrlbResult a = crlb(anchors, truth, one_range_per_pair(anchors, 0.05), 2);
  const CrlbResult b = crlb(anchors, truth, one_range_per_pair(anchors, 0.10), 2);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_NEAR(b.trace_m2 / a.trace_m2, 4.0, 1e-9);
  // Rotating and translating the input does not change the bound (it is taken in the gauge).
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (auto& p : truth) p = rot * p + Eigen::Vector3d(3, -4, 0);
  const CrlbResult c = crlb(anchors, truth, one_range_per_pair(anchors, 0.05), 2);
  ASSERT_TRUE(c.ok);
  EXPECT_NEAR(c.trace_m2, a.trace_m2, 1e-9 * a.trace_m2);
}

TEST(Crlb, BiasAndFixedAnchors) {
  auto anchors = sim::anchor_specs(6);
  std::mt19937 rng(5);
  const auto truth = sim::random_layout(6, 20.0, rng);
  const auto ranges = one_range_per_pair(anchors, 0.05);
  const CrlbResult plain = crlb(anchors, truth, ranges, 2);
  const CrlbResult biased = crlb(anchors, truth, ranges, 2, true);
  ASSERT_TRUE(plain.ok && biased.ok);
  EXPECT_GT(biased.trace_m2, plain.trace_m2);  // a nuisance parameter never helps
  EXPECT_GT(biased.bias_variance_m2, 0.0);
  // Three fixed anchors pin the frame: they have no variance, the others less than in the gauge.
  for (int k = 0; k < 3; ++k) {
    anchors[static_cast<std::size_t>(k)].fixed = true;
    anchors[static_cast<std::size_t>(k)].position = truth[static_cast<std::size_t>(k)];
  }
  const CrlbResult pinned = crlb(anchors, truth, ranges, 2);
  ASSERT_TRUE(pinned.ok) << pinned.reason;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(pinned.covariance[static_cast<std::size_t>(k)].norm(), 0.0);
  EXPECT_LT(pinned.trace_m2, plain.trace_m2);
}

TEST(Crlb, SingularInformationIsReported) {
  const auto anchors = sim::anchor_specs(4);
  const auto truth = sim::square_layout(4, 10.0);
  std::vector<RangeSigma> ranges = {{1, 2, 0.05}, {2, 3, 0.05}, {3, 4, 0.05}};  // a chain: flexible
  const CrlbResult c = crlb(anchors, truth, ranges, 2);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.reason.find("singular"), std::string::npos) << c.reason;
}

TEST(MapFrame, GaugeFrameRule) {
  std::vector<Eigen::Vector3d> p = {{5, 5, 1}, {5, 15, 2}, {-5, 10, 3}, {0, 0, 0}};
  const auto g = to_gauge_frame(p, 2);
  EXPECT_NEAR(g[0].head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(g[1].y(), 0.0, 1e-12);
  EXPECT_GT(g[1].x(), 0.0);
  EXPECT_GT(g[2].y(), 0.0);
  EXPECT_DOUBLE_EQ(g[2].z(), 3.0);  // 2-D keeps z
  EXPECT_NEAR((g[3] - g[2]).norm(), (p[3] - p[2]).norm(), 1e-9);  // rigid
  const auto g3 = to_gauge_frame(p, 3);
  EXPECT_NEAR(g3[0].norm(), 0.0, 1e-12);
  EXPECT_NEAR(g3[1].y(), 0.0, 1e-12);
  EXPECT_NEAR(g3[1].z(), 0.0, 1e-12);
  EXPECT_NEAR(g3[2].z(), 0.0, 1e-12);
  EXPECT_GT(g3[2].y(), 0.0);
  EXPECT_GT(g3[3].z(), 0.0);
  EXPECT_THROW(to_gauge_frame({{0, 0, 0}, {1, 0, 0}}, 2), std::invalid_argument);
}

}  // namespace
}  // namespace uwb::calibration
