// Motion models: bounds, step limits, drift, the hull.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "uwb/sim/motion.hpp"

namespace uwb::sim {
namespace {

Box square(double lo, double hi) {
  Box b;
  b.min = Eigen::Vector3d(lo, lo, 0.0);
  b.max = Eigen::Vector3d(hi, hi, 2.0);
  return b;
}

TEST(Motion, KindNamesRoundTrip) {
  for (MotionKind k : {MotionKind::Static, MotionKind::Paper, MotionKind::RandomWalk, MotionKind::InHull}) {
    EXPECT_EQ(motion_kind_from_string(to_string(k)), k);
  }
  EXPECT_FALSE(motion_kind_from_string("teleport").has_value());
}

TEST(Motion, StaticNeverMoves) {
  MotionSpec s;
  MotionState st = initial_state(s, {1, 2, 0.5}, {});
  std::mt19937_64 rng(1);
  for (int i = 0; i < 100; ++i) advance(s, st, 0.5, square(0, 10), {}, rng);
  EXPECT_EQ(st.position, Eigen::Vector3d(1, 2, 0.5));
}

TEST(Motion, PaperStepsAreClampedAndStayInBounds) {
  MotionSpec s;
  s.kind = MotionKind::Paper;
  s.velocity = Eigen::Vector3d(0.3, -0.15, 0.0);  // 0.15 m and 0.075 m per 0.5 s step
  s.noise = 0.05;
  s.max_step = 0.1;
  const Box area = square(0, 5);
  MotionState st = initial_state(s, {2.5, 2.5, 0.3}, {});
  std::mt19937_64 rng(42);
  int flips = 0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d before = st.position;
    const double vx = st.velocity.x();
    advance(s, st, 0.5, area, {}, rng);
    ASSERT_TRUE(area.contains(st.position)) << i;
    // Away from the walls a step is at most max_step per axis (a reflection can only shorten it).
    ASSERT_LE(std::abs(st.position.x() - before.x()), 0.1 + 1e-12);
    ASSERT_LE(std::abs(st.position.y() - before.y()), 0.1 + 1e-12);
    ASSERT_DOUBLE_EQ(st.position.z(), 0.3);
    if (st.velocity.x() != vx) ++flips;
  }
  EXPECT_GT(flips, 10);  // it bounces between the walls rather than sticking to one
}

TEST(Motion, PaperDriftFollowsTheDirection) {
  MotionSpec s;
  s.kind = MotionKind::Paper;
  s.velocity = Eigen::Vector3d(0.04, 0.02, 0.0);
  s.noise = 0.05;
  MotionState st = initial_state(s, {0, 0, 0}, {});
  std::mt19937_64 rng(3);
  const int n = 400;
  for (int i = 0; i < n; ++i) advance(s, st, 1.0, square(-100, 100), {}, rng);
  // Uniform noise +-0.05 has sd 0.0289 per step; after n steps sd 0.58 m.
  EXPECT_NEAR(st.position.x(), 0.04 * n, 4 * 0.0289 * std::sqrt(n));
  EXPECT_NEAR(st.position.y(), 0.02 * n, 4 * 0.0289 * std::sqrt(n));
}

TEST(Motion, RandomWalkStaysInBounds) {
  MotionSpec s;
  s.kind = MotionKind::RandomWalk;
  s.noise = 0.3;
  s.max_step = 0.5;
  const Box area = square(-1, 1);
  MotionState st = initial_state(s, {0, 0, 1}, {});
  std::mt19937_64 rng(5);
  double moved = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const Eigen::Vector3d before = st.position;
    advance(s, st, 0.1, area, {}, rng);
    ASSERT_TRUE(area.contains(st.position));
    moved += (st.position - before).norm();
  }
  EXPECT_GT(moved, 1000.0);
}

TEST(Motion, HullWeightsReproduceAPointInside) {
  const std::vector<Eigen::Vector3d> a = {{0, 0, 0}, {8, 0, 0}, {8, 6, 0}, {0, 6, 0}};
  const auto w = hull_weights(a, {2, 4, 1});
  ASSERT_TRUE(w.has_value());
  double x = 0, y = 0, sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_GE((*w)[i], 0.0);
    x += (*w)[i] * a[i].x();
    y += (*w)[i] * a[i].y();
    sum += (*w)[i];
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(x, 2.0, 1e-9);
  EXPECT_NEAR(y, 4.0, 1e-9);
  EXPECT_FALSE(hull_weights(a, {9, 3, 0}).has_value());
  EXPECT_FALSE(hull_weights({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {1, 0, 0}).has_value());  // collinear
}

bool inside_convex_ccw(const std::vector<Eigen::Vector3d>& poly, const Eigen::Vector3d& p) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& a = poly[i];
    const Eigen::Vector3d& b = poly[(i + 1) % poly.size()];
    const double cross = (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
    if (cross < -1e-9) return false;
  }
  return true;
}

TEST(Motion, InHullTagFollowsMovingAnchorsAndStaysInside) {
  MotionSpec anchor;
  anchor.kind = MotionKind::Paper;
  anchor.noise = 0.05;  // small enough that the quadrilateral stays convex
  MotionSpec tag;
  tag.kind = MotionKind::InHull;
  tag.weights = {0.4, 0.3, 0.2, 0.1};
  tag.noise = 0.05;
  std::vector<Eigen::Vector3d> a = {{0, 0, 0.3}, {8, 0, 0.3}, {8, 6, 0.3}, {0, 6, 0.3}};
  std::vector<MotionState> as;
  const Box area = square(-3, 12);
  for (const auto& p : a) as.push_back(initial_state(anchor, p, {}));
  MotionState t = initial_state(tag, {0, 0, 1.0}, a);
  std::mt19937_64 rng(8);
  for (int i = 0; i < 200; ++i) {
    for (std::size_t k = 0; k < as.size(); ++k) {
      advance(anchor, as[k], 0.5, area, {}, rng);
      a[k] = as[k].position;
    }
    advance(tag, t, 0.5, area, a, rng);
    ASSERT_TRUE(inside_convex_ccw(a, t.position)) << "step " << i;
    ASSERT_DOUBLE_EQ(t.position.z(), 1.0);
  }
}

TEST(Motion, ValidateRejectsBadSpecs) {
  MotionSpec s;
  EXPECT_EQ(validate(s, 4), "");
  s.noise = -1;
  EXPECT_NE(validate(s, 4), "");
  s = MotionSpec{};
  s.kind = MotionKind::InHull;
  s.weights = {1, 1, 1};
  EXPECT_NE(validate(s, 4).find("one weight per anchor"), std::string::npos);
  s.weights = {0, 0, 0, 0};
  EXPECT_NE(validate(s, 4), "");
}

}  // namespace
}  // namespace uwb::sim
