// Degenerate or broken input is refused with a reason that names the cause; dropped input is counted.
#include "range_simulation.hpp"
#include "uwb/calibration/calibrator.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace uwb::calibration {
namespace {

std::vector<PairRange> exact_ranges(const std::vector<AnchorSpec>& a, const std::vector<Eigen::Vector3d>& p) {
  std::vector<PairRange> r;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = i + 1; j < a.size(); ++j) r.push_back({a[i].id, a[j].id, (p[i] - p[j]).norm(), 0.02, 5});
  return r;
}

void expect_refused(const Result& r, const std::string& word) {
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.anchors.empty());
  EXPECT_NE(r.reason.find(word), std::string::npos) << "reason: " << r.reason;
}

const std::vector<Eigen::Vector3d> kFive = {{0, 0, 0}, {10, 0, 0}, {10, 8, 0}, {0, 9, 0}, {5, 4, 0}};

TEST(Refusal, TooFewAnchors) {
  auto a = sim::anchor_specs(2);
  expect_refused(calibrate(a, exact_ranges(a, {{0, 0, 0}, {5, 0, 0}})), "too few anchors");
  auto b = sim::anchor_specs(3);
  Options three_d;
  three_d.dimensions = 3;
  expect_refused(calibrate(b, exact_ranges(b, {{0, 0, 0}, {5, 0, 0}, {0, 5, 1}}), three_d), "too few anchors");
}

TEST(Refusal, CollinearAnchorsIn2d) {
  auto a = sim::anchor_specs(5);
  std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {4, 0, 0}, {9, 0.05, 0}, {13, 0, 0}, {20, -0.05, 0}};
  expect_refused(calibrate(a, exact_ranges(a, p)), "collinear");
}

// Coplanar anchors in 3-D get a map in their plane (near_planar_test.cpp); collinear ones nothing.
TEST(Refusal, CollinearAnchorsIn3d) {
  auto a = sim::anchor_specs(5);
  std::vector<Eigen::Vector3d> p = {{0, 0, 1}, {4, 0, 1.05}, {9, 0.05, 0.95}, {13, 0, 1}, {20, -0.05, 1}};
  Options o;
  o.dimensions = 3;
  const Result r = calibrate(a, exact_ranges(a, p), o);
  expect_refused(r, "coplanar");
  expect_refused(r, "collinear");
}

TEST(Refusal, DisconnectedRangeGraph) {
  auto a = sim::anchor_specs(6);
  std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {10, 0, 0}, {5, 8, 0}, {20, 0, 0}, {30, 0, 0}, {25, 8, 0}};
  std::vector<PairRange> r;
  for (auto [i, j] : {std::pair{0, 1}, {0, 2}, {1, 2}, {3, 4}, {3, 5}, {4, 5}})
    r.push_back({a[static_cast<std::size_t>(i)].id, a[static_cast<std::size_t>(j)].id,
                 (p[static_cast<std::size_t>(i)] - p[static_cast<std::size_t>(j)]).norm(), 0.02, 5});
  expect_refused(calibrate(a, r), "disconnected");
}

TEST(Refusal, TooFewPairs) {
  auto a = sim::anchor_specs(4);
  const auto p = sim::square_layout(4, 10.0);
  auto r = exact_ranges(a, p);
  r.erase(r.begin() + 1, r.begin() + 3);  // 4 pairs for 5 free coordinates
  expect_refused(calibrate(a, r), "too few pairs");
  // An anchor with a single range cannot be placed in 2-D.
  auto b = sim::anchor_specs(5);
  auto rb = exact_ranges(b, kFive);
  rb.erase(std::remove_if(rb.begin(), rb.end(), [](const PairRange& x) { return x.to == 5 && x.from != 1; }), rb.end());
  const Result res = calibrate(b, rb);
  expect_refused(res, "too few pairs");
  EXPECT_NE(res.reason.find("anchor 5"), std::string::npos) << res.reason;
}

TEST(Refusal, FlexibleGraphWithEnoughPairs) {
  // A braced quadrilateral and a triangle hinged at anchor 4: 9 pairs for 9 coordinates, not rigid.
  auto a = sim::anchor_specs(6);
  std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {10, 0, 0}, {10, 8, 0}, {0, 9, 0}, {-6, 14, 0}, {4, 16, 0}};
  std::vector<PairRange> r;
  for (auto [i, j] : {std::pair{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}, {3, 4}, {3, 5}, {4, 5}})
    r.push_back({a[static_cast<std::size_t>(i)].id, a[static_cast<std::size_t>(j)].id,
                 (p[static_cast<std::size_t>(i)] - p[static_cast<std::size_t>(j)]).norm(), 0.02, 5});
  expect_refused(calibrate(a, r), "not rigid");
}

TEST(Refusal, BadRangesAreDroppedAndCounted) {
  auto a = sim::anchor_specs(5);
  auto r = exact_ranges(a, kFive);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.push_back({1, 2, nan, 0.02, 5});
  r.push_back({1, 3, -4.0, 0.02, 5});
  r.push_back({1, 4, 0.0, 0.02, 5});
  r.push_back({2, 3, 2000.0, 0.02, 5});
  r.push_back({2, 4, std::numeric_limits<double>::infinity(), 0.02, 5});
  r.push_back({1, 99, 5.0, 0.02, 5});
  r.push_back({3, 3, 5.0, 0.02, 5});
  r.push_back({3, 4, (kFive[2] - kFive[3]).norm(), nan, 5});  // a bad stddev only: used, as unknown
  const Result res = calibrate(a, r);
  ASSERT_TRUE(res.ok) << res.reason;
  EXPECT_EQ(res.input.received, r.size());
  EXPECT_EQ(res.input.dropped_invalid, 5u);
  EXPECT_EQ(res.input.dropped_unknown_id, 1u);
  EXPECT_EQ(res.input.dropped_self, 1u);
  EXPECT_EQ(res.input.stddev_ignored, 1u);
  EXPECT_EQ(res.input.used, r.size() - 7);
  ASSERT_FALSE(res.notes.empty());
  EXPECT_NE(res.notes.front().find("dropped"), std::string::npos);

  // When what remains is not enough, the refusal says what was dropped.
  auto b = sim::anchor_specs(3);
  std::vector<PairRange> rb = {{1, 2, 5.0, 0.02, 5}, {1, 3, nan, 0.02, 5}, {2, 3, -1.0, 0.02, 5}};
  const Result rr = calibrate(b, rb);
  expect_refused(rr, "dropped 2 invalid");
  expect_refused(calibrate(b, {{1, 2, nan, 0, 1}}), "no usable ranges");
  expect_refused(calibrate(b, {}), "no usable ranges");
}

TEST(Refusal, BadAnchorsAndOptions) {
  auto a = sim::anchor_specs(4);
  const auto r = exact_ranges(a, sim::square_layout(4, 10.0));
  auto dup = a;
  dup[3].id = dup[1].id;
  expect_refused(calibrate(dup, r), "appears twice");
  auto fixed = a;
  fixed[2].fixed = true;
  expect_refused(calibrate(fixed, r), "fixed but has no position");
  auto same = a;
  same[0].fixed = same[1].fixed = true;
  same[0].position = same[1].position = Eigen::Vector3d(1, 1, 0);
  expect_refused(calibrate(same, r), "same position");
  Options o;
  o.dimensions = 4;
  expect_refused(calibrate(a, r, o), "dimensions");
  o = Options{};
  o.loss_scale = -1;
  expect_refused(calibrate(a, r, o), "loss_scale");
  o = Options{};
  o.min_consensus_gap = std::numeric_limits<double>::quiet_NaN();
  expect_refused(calibrate(a, r, o), "min_consensus_gap");
}

TEST(Refusal, PaperNeedsRangesFromAnchorsZeroAndOne) {
  auto a = sim::anchor_specs(5);
  auto r = exact_ranges(a, kFive);
  r.erase(std::remove_if(r.begin(), r.end(), [](const PairRange& x) { return x.from == 2 && x.to == 5; }), r.end());
  Options paper;
  paper.method = Method::Paper;
  expect_refused(calibrate(a, r, paper), "Paper method needs");
  EXPECT_TRUE(calibrate(a, r).ok);  // Robust completes the missing pair from the others
}

TEST(Refusal, ExactDataIsSolvedExactly) {
  auto a = sim::anchor_specs(5);
  const Result r = calibrate(a, exact_ranges(a, kFive));
  ASSERT_TRUE(r.ok) << r.reason;
  const auto expect = to_gauge_frame(kFive, 2);
  for (std::size_t i = 0; i < kFive.size(); ++i) EXPECT_LT((r.anchors[i].position - expect[i]).norm(), 1e-6);
  EXPECT_LT(r.residual_rms_m, 1e-6);
  EXPECT_TRUE(r.discounted.empty());
}

// 8 anchors on the square (corners and edge midpoints), exact ranges; `long_pairs` of anchor 6's
// (index 5) seven pairs made NLOS (+0.8 m, +1.3 m, ...).
std::vector<PairRange> square8_with_nlos_at_anchor6(const std::vector<AnchorSpec>& a, int long_pairs) {
  const auto p = sim::square_layout(8, 20.0);
  auto r = exact_ranges(a, p);
  int made = 0;
  for (auto& x : r) {
    if ((x.from == 6 || x.to == 6) && made < long_pairs) x.distance_m += 0.8 + 0.5 * made++;
  }
  return r;
}

TEST(Refusal, MostOfOneAnchorsRangesNlos) {
  // 4 of 7 disagree: the 3 that agree fix the anchor, but 3 NLOS ranges can agree on a wrong
  // point as well; the round is refused and the reason names the anchor (the rival map, found
  // by trying the anchor where its other ranges put it, or the count of its disagreeing pairs).
  auto a = sim::anchor_specs(8);
  const Result r = calibrate(a, square8_with_nlos_at_anchor6(a, 4));
  expect_refused(r, "ambiguous outlier");
  const bool named = r.reason.find("place anchor 6 ") != std::string::npos ||
                     r.reason.find("anchor 6: 4 of its 7 ranged pairs disagree") != std::string::npos;
  EXPECT_TRUE(named) << r.reason;
  // 3 of 7: the other 4 outvote them; solved, the 3 reported.
  const Result ok = calibrate(a, square8_with_nlos_at_anchor6(a, 3));
  ASSERT_TRUE(ok.ok) << ok.reason;
  EXPECT_EQ(ok.discounted.size(), 3u);
  const auto expect = to_gauge_frame(sim::square_layout(8, 20.0), 2);
  for (std::size_t i = 0; i < expect.size(); ++i) EXPECT_LT((ok.anchors[i].position - expect[i]).norm(), 1e-3);
}

TEST(Refusal, AnAmbiguousRoundCanBePublishedWithItsSuspectsCovarianceGrown) {
  // The same 4-of-7 round with refuse_ambiguous_outliers off (the deployment's default): a map,
  // a note that names anchor 6, and a covariance that covers where it may really be.
  auto a = sim::anchor_specs(8);
  Options o;
  o.refuse_ambiguous_outliers = false;
  const Result r = calibrate(a, square8_with_nlos_at_anchor6(a, 4), o);
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_FALSE(r.notes.empty());
  bool named = false;
  for (const auto& n : r.notes) named = named || (n.find("ambiguous outlier") != std::string::npos &&
                                                   n.find("covariance grown for anchor(s) 6") != std::string::npos);
  EXPECT_TRUE(named) << r.notes.front();
  const auto expect = to_gauge_frame(sim::square_layout(8, 20.0), 2);
  const Eigen::Vector3d err = r.anchors[5].position - expect[5];
  const Eigen::Matrix2d cov = r.anchors[5].covariance.topLeftCorner<2, 2>();
  // Inside the 3-sigma ellipse: err^T C^-1 err <= 9 (xy; z is the known height).
  EXPECT_LE(err.head<2>().dot(cov.ldlt().solve(err.head<2>())), 9.0) << "error " << err.transpose();
  EXPECT_GT(std::sqrt(cov.trace()), 0.3);  // grown: the clean ranges alone would say millimetres
}

}  // namespace
}  // namespace uwb::calibration
