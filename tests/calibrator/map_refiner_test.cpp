// uwb::calibration::MapRefiner on simulated traffic with truth: moving tags refine a taped map
// (positions and device offsets), standing tags add nothing after their first update, rounds fuse
// with the map they refine, and the covariance stays honest (NEES over seeded Monte-Carlo runs).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "uwb/calibration/map_refiner.hpp"

namespace uwb::calibration {
namespace {

// 8 anchors on a 7 x 6 m room at ~1 m, each with its own range offset; tags wander at 0.97 m.
struct Site {
  std::vector<Eigen::Vector3d> anchors;
  std::vector<double> offsets;
  std::vector<double> tag_offsets;
};

Site make_site(std::mt19937& rng) {
  Site s;
  const double xs[] = {-3.5, 0.0, 3.5, 3.5, 3.5, 0.0, -3.5, -3.5};
  const double ys[] = {3.0, 3.0, 3.0, 0.0, -3.0, -3.0, -3.0, 0.0};
  std::normal_distribution<double> offset(0.17, 0.06);
  for (int i = 0; i < 8; ++i) {
    s.anchors.emplace_back(xs[i], ys[i], 1.04);
    s.offsets.push_back(offset(rng));
  }
  for (int t = 0; t < 3; ++t) s.tag_offsets.push_back(offset(rng));
  return s;
}

std::vector<AnchorEstimate> taped(const Site& s, std::mt19937& rng, double error_m, double sigma_m) {
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  std::vector<AnchorEstimate> map;
  for (std::size_t i = 0; i < s.anchors.size(); ++i) {
    AnchorEstimate a;
    a.id = static_cast<std::uint16_t>(i + 1);
    const double t = angle(rng);
    a.position = s.anchors[i] + error_m * Eigen::Vector3d(std::cos(t), std::sin(t), 0.0);
    a.covariance = sigma_m * sigma_m * Eigen::Matrix3d::Identity();
    map.push_back(a);
  }
  return map;
}

// Tag t at time k (10 Hz): a smooth path through the room, or standing still.
Eigen::Vector3d tag_at(int t, int k, bool moving) {
  const double s = moving ? 0.05 * k : 0.0;
  return {2.8 * std::sin(0.37 * s + 2.0 * t), 2.4 * std::cos(0.23 * s + 1.3 * t), 0.97};
}

// One update: true distance + offsets + a per-pair error that holds over 0.5 m of the tag's path
// (multipath) + white noise.
TagUpdate simulate(const Site& s, int t, int k, bool moving, std::mt19937& rng, bool exact = false) {
  std::normal_distribution<double> white(0.0, exact ? 0.0 : 0.03), pair(0.0, exact ? 0.0 : 0.05);
  const Eigen::Vector3d x = tag_at(t, k, moving);
  TagUpdate u{static_cast<std::uint16_t>(100 + t), 0.1 * k, {}};
  std::mt19937 pair_rng(static_cast<unsigned>(1000 * t + std::lround(moving ? 0.05 * k / 0.5 : 0)));
  for (std::size_t a = 0; a < s.anchors.size(); ++a) {
    const double systematic = pair(pair_rng);
    const double d = (x - s.anchors[a]).norm() + s.offsets[a] + s.tag_offsets[static_cast<std::size_t>(t)];
    u.ranges.push_back({static_cast<std::uint16_t>(a + 1), d + systematic + white(rng), 0.03});
  }
  return u;
}

RefinerOptions options() {
  RefinerOptions o;
  o.tag_dimensions = 2;
  o.tag_height_m = 0.97;
  o.systematic_sigma_m = 0.05;
  return o;
}

// Horizontal errors of the anchors' relative geometry (centroid removed): the part the tags see.
double shape_error(const Site& s, const std::vector<AnchorEstimate>& map) {
  Eigen::Vector2d dc = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < map.size(); ++i) dc += (map[i].position - s.anchors[i]).head<2>() / map.size();
  double sum = 0.0;
  for (std::size_t i = 0; i < map.size(); ++i) sum += ((map[i].position - s.anchors[i]).head<2>() - dc).norm();
  return sum / map.size();
}

// Removes what no range sees from 2n horizontal coordinates: M = I - G (G^T G)^-1 G^T, G the
// rigid motions of the plane (x, y translations, rotation about the centroid) at the true anchors.
Eigen::MatrixXd rigid_projection(const Site& s) {
  const int n = static_cast<int>(s.anchors.size());
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& a : s.anchors) c += a.head<2>() / n;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d r = s.anchors[static_cast<std::size_t>(i)].head<2>() - c;
    g(2 * i, 0) = g(2 * i + 1, 1) = 1.0;
    g(2 * i, 2) = -r.y();
    g(2 * i + 1, 2) = r.x();
  }
  return Eigen::MatrixXd::Identity(2 * n, 2 * n) - g * (g.transpose() * g).ldlt().solve(g.transpose());
}

// RMS per anchor of the horizontal errors with the rigid motion projected out: the map's shape.
double shape_rms(const Site& s, const std::vector<AnchorEstimate>& map) {
  const int n = static_cast<int>(map.size());
  Eigen::VectorXd e(2 * n);
  for (int i = 0; i < n; ++i)
    e.segment<2>(2 * i) = (map[static_cast<std::size_t>(i)].position - s.anchors[static_cast<std::size_t>(i)]).head<2>();
  return std::sqrt((rigid_projection(s) * e).squaredNorm() / n);
}

struct Session {
  std::vector<AnchorEstimate> map;
  int counted = 0;
};

Session run_session(const Site& s, std::vector<AnchorEstimate> start, bool moving, std::mt19937& rng, int steps = 1000,
                    bool exact = false) {
  MapRefiner refiner(options());
  refiner.reset(start, 0.0);
  Session out;
  for (int k = 0; k < steps; ++k) {
    for (int t = 0; t < 3; ++t) out.counted += refiner.add(simulate(s, t, k, moving, rng, exact)) ? 1 : 0;
    if (k % 50 == 49) refiner.refine(0.1 * k);
  }
  out.map = refiner.map();
  return out;
}

// The bound on the shape error: the refiner's own covariance after the same session with exact
// ranges, the inverse information of the prior and the counted updates at the truth (the
// Cramér-Rao bound of the refiner's model), with the rigid motion projected out (rigid_projection):
// sqrt(tr(M P M^T) / n).
double shape_bound(const Site& s, const std::vector<AnchorEstimate>& start, std::mt19937& rng) {
  MapRefiner refiner(options());
  refiner.reset(start, 0.0);
  for (int k = 0; k < 1000; ++k) {
    for (int t = 0; t < 3; ++t) refiner.add(simulate(s, t, k, true, rng, true));
    if (k % 50 == 49) refiner.refine(0.1 * k);
  }
  const Eigen::MatrixXd joint = refiner.joint_covariance();
  const int n = static_cast<int>(start.size());
  Eigen::MatrixXd xy(2 * n, 2 * n);  // the horizontal coordinates' block
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) xy.block<2, 2>(2 * i, 2 * j) = joint.block<2, 2>(3 * i, 3 * j);
  const Eigen::MatrixXd m = rigid_projection(s);
  return std::sqrt((m * xy * m.transpose()).trace() / n);
}

TEST(MapRefiner, MovingTagsRefineATapedMapWithAnHonestCovariance) {
  double before = 0.0, after = 0.0, nees = 0.0, offset_error = 0.0, sq_after = 0.0, bound = 0.0;
  const int runs = 20;
  for (int r = 0; r < runs; ++r) {
    std::mt19937 rng(100 + r);
    const Site s = make_site(rng);
    const auto start = taped(s, rng, 0.2, 0.3);
    const Session session = run_session(s, start, true, rng);
    before += shape_error(s, start) / runs;
    after += shape_error(s, session.map) / runs;
    sq_after += shape_rms(s, session.map) * shape_rms(s, session.map) / runs;
    bound += shape_bound(s, start, rng) / runs;
    double mean_offset = 0.0, true_mean = 0.0;
    for (std::size_t i = 0; i < s.offsets.size(); ++i) {
      mean_offset += session.map[i].range_offset / s.offsets.size();
      true_mean += s.offsets[i] / s.offsets.size();
    }
    for (std::size_t i = 0; i < s.anchors.size(); ++i) {
      const Eigen::Vector2d e = (session.map[i].position - s.anchors[i]).head<2>();
      nees += e.dot(session.map[i].covariance.topLeftCorner<2, 2>().ldlt().solve(e)) / (runs * s.anchors.size());
      // The common offset trades with the tags' own: only the deviations are seen.
      offset_error += std::fabs((session.map[i].range_offset - mean_offset) - (s.offsets[i] - true_mean)) /
                      (runs * s.anchors.size());
    }
  }
  std::printf("[refiner] 20 runs, 3 moving tags, 100 s: anchor shape error %.4f -> %.4f m (RMS %.4f m, its bound "
              "%.4f m), NEES %.2f (2 expected), offset deviation error %.4f m\n",
              before, after, std::sqrt(sq_after), bound, nees, offset_error);
  // The bound below is the property; this one says the tape is mostly gone. The simulation's pair
  // errors are symmetric and it has no NLOS, so the refiner's long-only outlier test (right for
  // real ranges, see tag_fix_options) keeps a short tail a two-sided test would drop: 0.31 of the
  // tape where the two-sided test gave 0.30, with the RMS at 1.02 x its bound.
  EXPECT_LT(after, 0.35 * before);
  EXPECT_LT(offset_error, 0.03);
  EXPECT_LT(nees, 2.0 * 2.0);  // honest within 2x: the rigid motion is the survey's, and is in it
  EXPECT_LT(std::sqrt(sq_after), 1.3 * bound);  // sequential windows of a robust loss: near the batch bound (1.07x)
}

TEST(MapRefiner, StandingTagsCountOnceAndBarelyMoveTheMap) {
  std::mt19937 rng(7);
  const Site s = make_site(rng);
  const auto start = taped(s, rng, 0.2, 0.3);
  const Session session = run_session(s, start, false, rng, 300);
  EXPECT_EQ(session.counted, 3);  // the first update of each tag
  // Too few updates ever counted: nothing refined, the survey kept.
  for (std::size_t i = 0; i < start.size(); ++i) EXPECT_EQ(session.map[i].position, start[i].position);
}

// A round of inter-anchor ranges fused with the map: the offsets' common value, which tags
// cannot see, comes from the round, and positions tighten.
TEST(MapRefiner, ARoundFusesWithTheMapAndGivesTheCommonOffset) {
  std::mt19937 rng(11);
  const Site s = make_site(rng);
  MapRefiner refiner(options());
  const auto start = taped(s, rng, 0.2, 0.3);
  refiner.reset(start, 0.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<PairRange> round;
  for (std::size_t i = 0; i < s.anchors.size(); ++i)
    for (std::size_t j = i + 1; j < s.anchors.size(); ++j)
      round.push_back({static_cast<std::uint16_t>(i + 1), static_cast<std::uint16_t>(j + 1),
                       (s.anchors[i] - s.anchors[j]).norm() + s.offsets[i] + s.offsets[j] + noise(rng), 0.02, 5});
  refiner.add_pairs(round);
  ASSERT_EQ(refiner.pending_pairs(), round.size());
  const Refinement r = refiner.refine(1.0);
  ASSERT_TRUE(r.ok) << r.reason;
  double mean_offset = 0.0, true_mean = 0.0;
  for (std::size_t i = 0; i < s.offsets.size(); ++i) {
    mean_offset += r.anchors[i].range_offset / s.offsets.size();
    true_mean += s.offsets[i] / s.offsets.size();
  }
  EXPECT_NEAR(mean_offset, true_mean, 0.05);
  EXPECT_LT(shape_error(s, r.anchors), 0.5 * shape_error(s, start));
  for (const auto& a : r.anchors) EXPECT_LT(a.covariance(0, 0), 0.3 * 0.3);
}

// Worth publishing: a change of shape beyond the anchor's sigma given the others, even while the
// survey's frame (the whole map's translation) stays as uncertain as the survey said.
TEST(MapRefiner, MovedBeyondSigmaIsTheAnchorsSigmaGivenTheOthers) {
  std::mt19937 rng(5);
  const Site s = make_site(rng);
  const auto start = taped(s, rng, 0.2, 0.3);
  MapRefiner refiner(options());
  refiner.reset(start, 0.0);
  EXPECT_FALSE(refiner.moved_beyond_sigma(start));
  for (int k = 0; k < 300; ++k)
    for (int t = 0; t < 3; ++t) refiner.add(simulate(s, t, k, true, rng));
  ASSERT_TRUE(refiner.refine(30.0).ok);
  const auto refined = refiner.map();
  EXPECT_TRUE(refiner.moved_beyond_sigma(start));
  EXPECT_FALSE(refiner.moved_beyond_sigma(refined));
  auto nudged = refined;
  nudged[3].position.x() += 0.002;  // 2 mm: far below any anchor's sigma
  EXPECT_FALSE(refiner.moved_beyond_sigma(nudged));
  EXPECT_TRUE(refiner.moved_beyond_sigma(std::vector<AnchorEstimate>(refined.begin(), refined.end() - 1)));
}

TEST(MapRefiner, RefusesWithoutAMapOrEnoughUpdates) {
  MapRefiner refiner(options());
  EXPECT_FALSE(refiner.refine(0.0).ok);
  EXPECT_FALSE(refiner.add(TagUpdate{100, 0.0, {{1, 2.0, 0.0}}}));
  RefinerOptions bad = options();
  bad.loss_scale = 0.0;
  EXPECT_NE(validate_refiner_options(bad), nullptr);
  EXPECT_EQ(validate_refiner_options(options()), nullptr);
}

// A refinement that fails leaves the map as it was and keeps what was added for the next one.
TEST(MapRefiner, AFailedRefinementKeepsItsUpdates) {
  std::mt19937 rng(3);
  const Site s = make_site(rng);
  const auto start = taped(s, rng, 0.2, 0.3);
  MapRefiner refiner(options());
  // A covariance that is not one (negative variances): the adjustment cannot take it as a prior.
  const Eigen::MatrixXd broken = -Eigen::MatrixXd::Identity(32, 32);
  refiner.reset(start, 0.0, &broken);
  for (int k = 0; k < 200; ++k) refiner.add(simulate(s, k % 3, k, true, rng));
  const std::size_t pending = refiner.pending_updates();
  ASSERT_GE(pending, refiner.options().min_updates);
  const Refinement r = refiner.refine(20.0);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(refiner.pending_updates(), pending) << r.reason;
  for (std::size_t i = 0; i < start.size(); ++i) EXPECT_EQ(refiner.map()[i].position, start[i].position);
}

}  // namespace
}  // namespace uwb::calibration
