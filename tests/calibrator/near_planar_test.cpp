// 3-D anchors near one plane (issue #25 item 5): a map in the plane, whose z comes from the
// anchors' heights where every one is given, else is the anchors' plane; said so in the covariance.
#include "range_simulation.hpp"
#include "uwb/calibration/calibrator.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace uwb::calibration {
namespace {

// A room of 10 m x 8 m, anchors on the walls at 1.0-1.45 m: closer to one plane than min_extent_m.
const std::vector<Eigen::Vector3d> kRoom = {{0, 0, 1.2},  {10, 0, 1.0}, {10, 8, 1.4},
                                            {0, 8, 1.1},  {5, 0, 1.3},  {5, 8, 1.45}};

std::vector<PairRange> ranges_of(const std::vector<AnchorSpec>& a, const std::vector<Eigen::Vector3d>& p, double sigma,
                                 std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<PairRange> r;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = i + 1; j < a.size(); ++j)
      r.push_back({a[i].id, a[j].id, (p[i] - p[j]).norm() + noise(rng) / std::sqrt(20.0), sigma, 20});
  return r;
}

Options three_d() {
  Options o;
  o.dimensions = 3;
  return o;
}

// The truth's horizontal positions in the map's frame: anchor 0 at the origin, anchor 1 on +x.
std::vector<Eigen::Vector2d> truth_in_gauge(const std::vector<Eigen::Vector3d>& p) {
  const Eigen::Vector2d d = (p[1] - p[0]).head<2>();
  const Eigen::Rotation2Dd turn(-std::atan2(d.y(), d.x()));
  std::vector<Eigen::Vector2d> out;
  for (const auto& x : p) out.push_back(turn * (x - p[0]).head<2>());
  return out;
}

bool noted(const Result& r, const std::string& words) {
  for (const auto& n : r.notes)
    if (n.find(words) != std::string::npos) return true;
  return false;
}

// No heights: the plane of the anchors is the map's xy-plane, z 0 with min_extent_m's SD.
TEST(NearPlanar, WithoutHeightsAMapInTheAnchorsPlane) {
  auto a = sim::anchor_specs(kRoom.size());
  std::mt19937 rng(1);
  const Options o = three_d();
  const Result r = calibrate(a, ranges_of(a, kRoom, 0.05, rng), o);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_TRUE(noted(r, "heights unknown"));
  const auto truth = truth_in_gauge(kRoom);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(r.anchors[i].position.z(), 0.0);
    EXPECT_DOUBLE_EQ(r.anchors[i].covariance(2, 2), i == 0 ? 0.0 : 2.0 * o.min_extent_m * o.min_extent_m);
    EXPECT_LT((r.anchors[i].position.head<2>() - truth[i]).norm(), 0.1) << "anchor " << i;
  }
}

// With a fixed anchor the frame is its, and its z is not in the anchors' plane: heights needed.
TEST(NearPlanar, WithAFixedAnchorAndNoHeightsTheRefusalSaysWhatWouldDecideIt) {
  auto a = sim::anchor_specs(kRoom.size());
  a[0].fixed = true;
  a[0].position = kRoom[0];
  std::mt19937 rng(5);
  const Result r = calibrate(a, ranges_of(a, kRoom, 0.05, rng), three_d());
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("coplanar"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("height"), std::string::npos) << r.reason;
}

TEST(NearPlanar, WithHeightsAMapInThePlaneWithItsZFromThem) {
  auto a = sim::anchor_specs(kRoom.size());
  for (std::size_t i = 0; i < a.size(); ++i) a[i].height = kRoom[i].z();
  std::mt19937 rng(2);
  Options o = three_d();
  const Result r = calibrate(a, ranges_of(a, kRoom, 0.05, rng), o);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_TRUE(noted(r, "each anchor's z its height"));
  const auto truth = truth_in_gauge(kRoom);
  const double var = o.near_planar_height_sigma_m * o.near_planar_height_sigma_m;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(r.anchors[i].position.z(), kRoom[i].z() - kRoom[0].z(), 1e-9) << "anchor " << i;
    EXPECT_DOUBLE_EQ(r.anchors[i].covariance(2, 2), i == 0 ? 0.0 : 2.0 * var) << "anchor " << i;
    EXPECT_LT((r.anchors[i].position.head<2>() - truth[i]).norm(), 0.1) << "anchor " << i;
  }
  // The joint covariance says the same: heights relative to the origin anchor's share its error.
  EXPECT_DOUBLE_EQ(r.joint_covariance(3 * 2 + 2, 3 * 3 + 2), var);
}

// Seeded Monte Carlo: the horizontal errors lie inside the map's own 3 sigma (chi-square, 2 dof).
TEST(NearPlanar, TheHorizontalCovarianceCoversTheErrors) {
  auto a = sim::anchor_specs(kRoom.size());
  for (std::size_t i = 0; i < a.size(); ++i) a[i].height = kRoom[i].z();
  Calibrator calibrator(three_d());
  const auto truth = truth_in_gauge(kRoom);
  std::mt19937 rng(3);
  int inside = 0, coords = 0;
  double ss = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const Result r = calibrator.calibrate(a, ranges_of(a, kRoom, 0.05, rng));
    ASSERT_TRUE(r.ok) << r.reason;
    for (std::size_t i = 1; i < a.size(); ++i) {  // anchor 0 is the origin
      const Eigen::Vector2d e = r.anchors[i].position.head<2>() - truth[i];
      const Eigen::Matrix2d c = r.anchors[i].covariance.topLeftCorner<2, 2>();
      ss += e.squaredNorm();
      const double m = i == 1 ? e.x() * e.x() / c(0, 0) : e.dot(c.ldlt().solve(e));  // anchor 1: x only
      inside += m <= (i == 1 ? 9.0 : 11.83) ? 1 : 0;
      ++coords;
    }
  }
  std::printf("[near-planar] 6 anchors near one plane, 5 cm ranges: horizontal RMSE %.3f m, %.1f %% inside 3 sigma\n",
              std::sqrt(ss / coords), 100.0 * inside / coords);
  EXPECT_GE(static_cast<double>(inside) / coords, 0.95);
}

TEST(NearPlanar, AnchorsWellOffOnePlaneAreSolvedIn3d) {
  std::vector<Eigen::Vector3d> p = kRoom;
  for (std::size_t i = 0; i < p.size(); ++i) p[i].z() = i % 2 ? 0.5 : 3.0;
  auto a = sim::anchor_specs(p.size());
  for (std::size_t i = 0; i < a.size(); ++i) a[i].height = p[i].z();
  std::mt19937 rng(4);
  const Result r = calibrate(a, ranges_of(a, p, 0.05, rng), three_d());
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_FALSE(noted(r, "near one plane"));
  EXPECT_GT(r.anchors[3].covariance(2, 2), 0.0);  // z from the ranges
  EXPECT_LT(r.anchors[3].covariance(2, 2), 2.0 * 0.01);
}

}  // namespace
}  // namespace uwb::calibration
