// A map in the paper's gauge read as its shape (uwb/localization/shape_covariance.hpp).
//
// The gauge covariances here are not computed with the function's own algebra: anchors are moved
// by independent errors about their true places, the moved map is put into the gauge the way the
// calibrator's frame is defined (anchor 0 to the origin, anchor 1 onto +x, in 3-D anchor 2 into the
// xy-plane), and the covariance of the result over many draws is what a calibrator would state.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <vector>

#include "rigid_alignment.hpp"
#include "scenarios.hpp"
#include "uwb/localization/localizer.hpp"
#include "uwb/localization/shape_covariance.hpp"

namespace uwb::localization {
namespace {

// Positions into the gauge: a rigid motion (a proper rotation) of the map.
std::vector<Eigen::Vector3d> into_gauge(std::vector<Eigen::Vector3d> p, int dims) {
  const Eigen::Vector3d origin = p[0];
  for (auto& x : p) x.head(dims) -= origin.head(dims);
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  if (dims == 2) {
    const double a = std::atan2(p[1].y(), p[1].x());
    r.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(-a).toRotationMatrix();
  } else {
    const Eigen::Vector3d ex = p[1].normalized();
    const Eigen::Vector3d ez = ex.cross(p[2]).normalized();
    r.row(0) = ex;
    r.row(1) = ez.cross(ex);
    r.row(2) = ez;
  }
  for (auto& x : p) x = r * x;
  return p;
}

struct GaugeMap {
  std::vector<MapAnchor> anchors;  // the true map in the gauge, with the gauge covariances
};

// The true anchors in the gauge, and the covariance of the gauge image of errors e_j ~ N(0, s_j^2 I).
GaugeMap gauge_map(const std::vector<Eigen::Vector3d>& truth, const std::vector<double>& s, int dims, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const std::vector<Eigen::Vector3d> true_gauge = into_gauge(truth, dims);
  std::vector<Eigen::Matrix3d> sum(truth.size(), Eigen::Matrix3d::Zero());
  const int draws = 20000;
  for (int k = 0; k < draws; ++k) {
    std::vector<Eigen::Vector3d> moved = truth;
    for (std::size_t j = 0; j < moved.size(); ++j)
      for (int c = 0; c < dims; ++c) moved[j](c) += s[j] * unit(rng);
    const std::vector<Eigen::Vector3d> g = into_gauge(moved, dims);
    for (std::size_t j = 0; j < g.size(); ++j) {
      const Eigen::Vector3d e = g[j] - true_gauge[j];
      sum[j] += e * e.transpose();
    }
  }
  GaugeMap out;
  for (std::size_t j = 0; j < truth.size(); ++j) {
    Eigen::Matrix3d c = sum[j] / draws;
    for (int a = 0; a < 3; ++a)  // the coordinates the gauge fixes come out ~1e-30: exactly 0
      for (int b = 0; b < 3; ++b)
        if (std::abs(c(a, b)) < 1e-12) c(a, b) = 0.0;
    out.anchors.push_back({true_gauge[j], c});
  }
  return out;
}

TEST(ShapeCovariance, RecoversEachAnchorsShapeErrorIn2d) {
  const auto truth = test::anchor_layout(6, 2);
  const std::vector<double> s = {0.05, 0.08, 0.03, 0.10, 0.06, 0.04};
  const GaugeMap m = gauge_map(truth, s, 2, 1);
  ASSERT_EQ(gauge_dimensions(m.anchors), 2);
  const auto shape = shape_covariances(m.anchors);
  ASSERT_TRUE(shape);
  for (std::size_t j = 0; j < s.size(); ++j) {
    EXPECT_NEAR(std::sqrt((*shape)[j](0, 0)), s[j], 0.1 * s[j]) << "anchor " << j;
    EXPECT_DOUBLE_EQ((*shape)[j](0, 0), (*shape)[j](1, 1));
    EXPECT_EQ((*shape)[j](2, 2), 0.0);
  }
  // The far anchors carry the frame's direction in the gauge: more than their shape's error.
  EXPECT_GT(std::sqrt(m.anchors[2].covariance.trace()), 3.0 * std::sqrt((*shape)[2].trace()));
}

TEST(ShapeCovariance, RecoversEachAnchorsShapeErrorIn3d) {
  const auto truth = test::anchor_layout(8, 3);
  const std::vector<double> s = {0.05, 0.07, 0.04, 0.09, 0.06, 0.05, 0.08, 0.03};
  const GaugeMap m = gauge_map(truth, s, 3, 2);
  ASSERT_EQ(gauge_dimensions(m.anchors), 3);
  const auto shape = shape_covariances(m.anchors);
  ASSERT_TRUE(shape);
  for (std::size_t j = 0; j < s.size(); ++j) {
    EXPECT_NEAR(std::sqrt((*shape)[j](0, 0)), s[j], 0.1 * s[j]) << "anchor " << j;
    EXPECT_DOUBLE_EQ((*shape)[j](2, 2), (*shape)[j](0, 0));
  }
}

TEST(ShapeCovariance, OnlyAMapInTheGaugeIsRead) {
  const auto truth = test::anchor_layout(5, 2);
  const GaugeMap gauge = gauge_map(truth, std::vector<double>(5, 0.05), 2, 3);
  ASSERT_TRUE(shape_covariances(gauge.anchors));

  std::vector<MapAnchor> survey = gauge.anchors;  // every anchor uncertain: a survey's frame
  for (auto& a : survey) a.covariance = Eigen::Matrix3d::Identity() * 0.09;
  EXPECT_EQ(gauge_dimensions(survey), 0);
  EXPECT_FALSE(shape_covariances(survey));

  std::vector<MapAnchor> two_fixed = gauge.anchors;  // anchors 0 and 1 known exactly
  two_fixed[1].covariance.setZero();
  EXPECT_EQ(gauge_dimensions(two_fixed), 0);

  std::vector<MapAnchor> fixed = gauge.anchors;  // the frame of a fixed anchor, not a gauge
  fixed[0].is_fixed = true;
  EXPECT_EQ(gauge_dimensions(fixed), 0);

  std::vector<MapAnchor> moved = gauge.anchors;  // anchor 0 away from the origin
  moved[0].position.x() += 1.0;
  EXPECT_EQ(gauge_dimensions(moved), 0);

  std::vector<MapAnchor> exact = gauge.anchors;  // no covariances at all
  for (auto& a : exact) a.covariance.setZero();
  EXPECT_EQ(gauge_dimensions(exact), 0);

  std::vector<MapAnchor> heights = gauge.anchors;  // a near-planar 3-D round: z from heights, its own SD
  for (std::size_t i = 1; i < heights.size(); ++i) heights[i].covariance(2, 2) = 0.02;
  EXPECT_EQ(gauge_dimensions(heights), 2);
  const auto with_heights = shape_covariances(heights);
  ASSERT_TRUE(with_heights);
  for (std::size_t i = 0; i < heights.size(); ++i) {
    EXPECT_EQ((*with_heights)[i](2, 2), heights[i].covariance(2, 2));
    EXPECT_EQ((*with_heights)[i](0, 0), (*shape_covariances(gauge.anchors))[i](0, 0));
  }

  // 3-D, anchors 0-2 on one line: the gauge does not fix the frame, nothing to read.
  const std::vector<MapAnchor> line = {{{0, 0, 0}, Eigen::Matrix3d::Zero()},
                                       {{5, 0, 0}, Eigen::Vector3d(0.01, 0, 0).asDiagonal()},
                                       {{10, 0, 0}, Eigen::Vector3d(0.01, 0.01, 0).asDiagonal()},
                                       {{3, 4, 2}, Eigen::Matrix3d::Identity() * 0.01}};
  EXPECT_EQ(gauge_dimensions(line), 3);
  EXPECT_FALSE(shape_covariances(line));

  std::vector<MapAnchor> two(gauge.anchors.begin(), gauge.anchors.begin() + 2);
  EXPECT_EQ(gauge_dimensions(two), 0);
}

// What it is for: tags fixed against maps whose anchors err about their true places, scored after
// aligning each map onto the truth by its anchors (the frame a map from ranges can be compared in).
// Taken as the gauge states them, the far anchors' covariances discount their ranges; read as the
// shape, the fixes are better and their 3-sigma still covers the errors.
TEST(ShapeCovariance, TagsFixedAgainstTheShapeAreBetterAndCovered) {
  const int dims = 2;
  const auto truth = test::anchor_layout(8, dims);
  const std::vector<double> s(truth.size(), 0.08);
  const GaugeMap reference = gauge_map(truth, s, dims, 4);
  const auto shape = shape_covariances(reference.anchors);
  ASSERT_TRUE(shape);
  Options options;
  options.dimensions = dims;
  options.tag_height = 1.0;
  const Localizer localizer(options);
  std::mt19937 rng(5);
  std::normal_distribution<double> unit(0.0, 1.0);
  double ss_gauge = 0.0, ss_shape = 0.0;
  int n = 0, covered = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Eigen::Vector3d> moved = truth;
    for (std::size_t j = 0; j < moved.size(); ++j)
      for (int c = 0; c < dims; ++c) moved[j](c) += s[j] * unit(rng);
    const std::vector<Eigen::Vector3d> map = into_gauge(moved, dims);
    // The best rigid motion of the map onto the truth, on the anchors.
    std::vector<Eigen::Vector2d> a, b;
    for (std::size_t j = 0; j < map.size(); ++j) {
      a.push_back(map[j].head<2>());
      b.push_back(truth[j].head<2>());
    }
    const uwb::test::Rigid2d t = uwb::test::rigid_alignment_2d(a, b);
    for (const Eigen::Vector3d& tag : test::tags_inside(8, dims)) {
      std::vector<AnchorRange> gauge_ranges, shape_ranges;
      for (std::size_t j = 0; j < map.size(); ++j) {
        AnchorRange r;
        r.anchor_position = map[j];
        r.distance_m = (tag - truth[j]).norm() + 0.02 * unit(rng);
        r.stddev_m = 0.02;
        r.anchor_covariance = reference.anchors[j].covariance;
        gauge_ranges.push_back(r);
        r.anchor_covariance = (*shape)[j];
        shape_ranges.push_back(r);
      }
      const Fix g = localizer.solve(gauge_ranges);
      const Fix f = localizer.solve(shape_ranges);
      ASSERT_TRUE(g.ok && f.ok);
      const auto error = [&](const Fix& x) {
        return Eigen::Vector2d(t.apply(x.position.head<2>()) - tag.head<2>());
      };
      ss_gauge += error(g).squaredNorm();
      ss_shape += error(f).squaredNorm();
      // In the aligned frame: the fix's covariance turned with the map.
      const Eigen::Matrix2d r = t.rotation;
      const Eigen::Matrix2d cov = r * f.covariance.topLeftCorner<2, 2>() * r.transpose();
      const Eigen::Vector2d e = error(f);
      covered += e.dot(cov.ldlt().solve(e)) <= 11.83 ? 1 : 0;  // chi-square 2 dof, 99.73 %
      ++n;
    }
  }
  const double rmse_gauge = std::sqrt(ss_gauge / n), rmse_shape = std::sqrt(ss_shape / n);
  std::printf("[shape] 8 anchors, shape error 0.08 m: tag RMSE %.3f m with the gauge covariance, %.3f m with the "
              "shape's; shape 3-sigma coverage %.1f %%\n",
              rmse_gauge, rmse_shape, 100.0 * covered / n);
  EXPECT_LT(rmse_shape, 0.9 * rmse_gauge);
  EXPECT_GE(static_cast<double>(covered) / n, 0.95);
}

}  // namespace
}  // namespace uwb::localization
