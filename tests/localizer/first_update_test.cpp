// Issue #25, item 4: a tag's range offset found from its first update. A tag whose ranges all read
// 0.7 m long (its antenna delay, uncorrected) is fixed from its very first update, with no range
// thrown out as NLOS, to within the noise (the bound with the offset unknown); an NLOS range is
// still detected with dimensions + 2 ranges and named with one more; a tracked offset that the
// ranges contradict is found again from the update. Fixed seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "scenarios.hpp"
#include "uwb/localization/crlb.hpp"
#include "uwb/localization/localizer.hpp"
#include "uwb/localization/tag_offset_tracker.hpp"

namespace uwb::localization {
namespace {

constexpr double kOffset = 0.7;  // what the tag adds to every range
constexpr double kNoise = 0.05;

// The node's outlier settings (localizer_node.cpp, solver_options), planar at 1 m.
Options node_like() {
  Options o;
  o.dimensions = 2;
  o.tag_height = 1.0;
  o.outliers_long_only = true;
  o.outlier_false_alarm = 0.01;
  o.refuse_ambiguous = false;
  return o;
}

struct Trials {
  int trials = 0, fixed = 0, left_out = 0;
  int named = 0, caught = 0;  // the NLOS range named and left out; named, or the fix flagged
  double sum_error2 = 0.0, sum_bound = 0.0, sum_offset_miss2 = 0.0;
  double rmse() const { return std::sqrt(sum_error2 / fixed); }
  double bound() const { return std::sqrt(sum_bound / trials); }
};

// Ranges of `tag` to the layout's anchors, kOffset long plus noise; `nlos` >= 0: that range is
// also `nlos_m` longer.
std::vector<AnchorRange> ranges_of(const std::vector<Eigen::Vector3d>& anchors, const Eigen::Vector3d& tag,
                                   std::mt19937_64& rng, int nlos = -1, double nlos_m = 0.0) {
  std::normal_distribution<double> noise(0.0, kNoise);
  auto ranges = test::exact_ranges(anchors, tag, kNoise);
  for (auto& r : ranges) r.distance_m += kOffset + noise(rng);
  if (nlos >= 0) ranges[static_cast<std::size_t>(nlos)].distance_m += nlos_m;
  return ranges;
}

// The tags inside the layout, and with `outside` those 1.5-4 m outside it too.
std::vector<Eigen::Vector3d> tags_of(int anchors, bool outside) {
  auto tags = test::tags_inside(anchors, 2);
  if (outside)
    for (const Eigen::Vector3d& t : test::tags_outside(anchors, 2)) tags.push_back(t);
  return tags;
}

// Every tag of tags_of(), `per_tag` draws each, solved as a new tag's first update: as the node
// solves it now (solve_tracked with the tracker's first prior), or `before` issue #25
// (Localizer::solve with the prior N(0, 0.15^2)).
Trials first_updates(int anchors, bool with_nlos, bool before = false, int per_tag = 100) {
  const auto layout = test::anchor_layout(anchors, 2);
  const Options o = node_like();
  const Localizer localizer(o);
  std::mt19937_64 rng(2500 + anchors);
  std::uniform_real_distribution<double> nlos_m(1.0, 3.0);
  Trials t;
  for (const Eigen::Vector3d& tag : tags_of(anchors, !with_nlos)) {
    for (int k = 0; k < per_tag; ++k) {
      const int bad = with_nlos ? k % anchors : -1;
      const auto ranges = ranges_of(layout, tag, rng, bad, with_nlos ? nlos_m(rng) : 0.0);
      const TagOffsetTracker tracker;
      const Fix fix = before ? localizer.solve(ranges, OffsetPrior{0.0, 0.15 * 0.15})
                             : solve_tracked(localizer, TagOffsetOptions{}, ranges, tracker.prior(7, 1.0));
      ++t.trials;
      t.sum_bound += crlb(tag, test::exact_ranges(layout, tag, kNoise), o, kFreeOffset).trace;
      if (!fix.ok) continue;
      ++t.fixed;
      t.left_out += fix.rejected_count > 0 ? 1 : 0;
      const bool named = fix.rejected_count == 1 && fix.rejected_index == static_cast<std::size_t>(bad);
      t.named += named ? 1 : 0;
      t.caught += named || !fix.consistent || fix.ambiguous ? 1 : 0;
      t.sum_error2 += (fix.position - tag).head<2>().squaredNorm();
      t.sum_offset_miss2 += (fix.offset_m - kOffset) * (fix.offset_m - kOffset);
    }
  }
  return t;
}

TEST(FirstUpdate, ATagThatReadsLongIsFixedFromItsFirstUpdate) {
  for (int anchors : {4, 5, 6, 8}) {
    const Trials now = first_updates(anchors, false);
    const Trials old = first_updates(anchors, false, true);
    std::printf("[first] %d anchors in 2-D, +%.1f m tag, first update: RMSE %.3f m (bound %.3f m), offset RMS "
                "miss %.3f m, fixed %d/%d, a range left out %d; with the N(0, 0.15^2) prior: RMSE %.3f m, left "
                "out %d\n",
                anchors, kOffset, now.rmse(), now.bound(), std::sqrt(now.sum_offset_miss2 / now.fixed), now.fixed,
                now.trials, now.left_out, old.rmse(), old.left_out);
    EXPECT_EQ(now.fixed, now.trials) << anchors;
    EXPECT_LE(now.left_out, now.trials / 50) << anchors;  // ~1 % false alarm where a range can be named
    EXPECT_LE(now.rmse(), 1.1 * now.bound()) << anchors;
    EXPECT_LE(now.rmse(), old.rmse()) << anchors;
  }
}

TEST(FirstUpdate, AnOutlierIsStillCaught) {
  // dimensions + 2 ranges (4 in 2-D): the misfit is detected (the fix is flagged inconsistent,
  // its covariance scaled), but with the offset free every 3 of them fit exactly, so no range can
  // be named. One range more and the NLOS range is named and left out. Tags inside the anchors
  // (outside, a free offset and an NLOS range leave the position poorly determined).
  for (int anchors : {4, 5, 6, 8}) {
    const Trials t = first_updates(anchors, true);
    std::printf("[first] %d anchors in 2-D, +%.1f m tag, one range +1..+3 m NLOS: named %d, named or flagged "
                "%d of %d, RMSE %.3f m (clean bound %.3f m)\n",
                anchors, kOffset, t.named, t.caught, t.trials, t.rmse(), t.bound());
    EXPECT_EQ(t.fixed, t.trials) << anchors;
    EXPECT_GE(t.caught, 0.95 * t.trials) << anchors;
    if (anchors >= 5) {
      EXPECT_GE(t.named, 0.9 * t.trials) << anchors;
    }
    if (anchors >= 6) {
      EXPECT_LE(t.rmse(), 1.5 * t.bound()) << anchors;
    }
  }
}

TEST(FirstUpdate, AnOffsetThatMovesIsFoundAgainFromTheUpdate) {
  // The tracker has learnt b = 0 (e.g. under the last map); now every range reads 0.7 m long.
  const auto layout = test::anchor_layout(6, 2);
  const Eigen::Vector3d tag(3.0, 6.5, 1.0);
  const Localizer localizer(node_like());
  TagOffsetTracker tracker;
  std::mt19937_64 rng(25);
  std::normal_distribution<double> noise(0.0, kNoise);
  for (int k = 0; k < 20; ++k) {
    auto ranges = test::exact_ranges(layout, tag, kNoise);
    for (auto& r : ranges) r.distance_m += noise(rng);
    ASSERT_TRUE(tracker.update(7, k, solve_tracked(localizer, TagOffsetOptions{}, ranges, tracker.prior(7, k)), 2));
  }
  ASSERT_NEAR(tracker.state(7)->mean_m, 0.0, 0.05);
  const OffsetPrior prior = tracker.prior(7, 20.0);
  const auto ranges = ranges_of(layout, tag, rng);
  const Fix stuck = localizer.solve(ranges, prior);
  const Fix fix = solve_tracked(localizer, TagOffsetOptions{}, ranges, prior);
  ASSERT_TRUE(fix.ok);
  EXPECT_TRUE(stuck.rejected_count > 0 || !stuck.consistent);  // the tracked prior alone misfits
  EXPECT_EQ(fix.rejected_count, 0);
  EXPECT_TRUE(fix.consistent);
  EXPECT_LT((fix.position - tag).head<2>().norm(), 5.0 * kNoise);
  EXPECT_NEAR(fix.offset_m, kOffset, 3.0 * std::sqrt(fix.offset_variance_m2));
  ASSERT_TRUE(tracker.update(7, 20.0, fix, 2));
  EXPECT_NEAR(tracker.state(7)->mean_m, kOffset, 0.1);
}

TEST(FirstUpdate, AnUpdateThatAgreesWithItsPriorIsSolvedOnce) {
  // A range left out under a prior the ranges agree with stays left out (the free offset would
  // absorb part of the NLOS range instead).
  const auto layout = test::anchor_layout(6, 2);
  const Eigen::Vector3d tag(5.0, 2.0, 1.0);
  std::mt19937_64 rng(26);
  auto ranges = ranges_of(layout, tag, rng, 2, 1.5);
  const Localizer localizer(node_like());
  const OffsetPrior prior{kOffset, 0.03 * 0.03};
  const Fix fix = solve_tracked(localizer, TagOffsetOptions{}, ranges, prior);
  ASSERT_TRUE(fix.ok);
  EXPECT_EQ(fix.rejected_count, 1);
  EXPECT_EQ(fix.rejected_index, std::size_t{2});
  const Fix direct = localizer.solve(ranges, prior);
  EXPECT_EQ(fix.position, direct.position);
}

TEST(FirstUpdate, DimensionsPlusOneRangesDetermineAFreeOffset) {
  const Eigen::Vector3d tag(3.0, 4.0, 1.0);
  auto ranges = test::exact_ranges(test::anchor_layout(4, 2), tag, 0.05);
  ranges.pop_back();
  for (auto& r : ranges) r.distance_m += kOffset;
  Options o = node_like();
  o.check_mirror = false;  // 3 ranges and a free offset: a second exact solution may exist
  const Fix fix = Localizer(o).solve(ranges, OffsetPrior{0.0, kFreeOffset});
  ASSERT_TRUE(fix.ok) << fix.reason;
  EXPECT_EQ(fix.dof, 0);
  EXPECT_LT((fix.position - tag).norm(), 1e-6);
  EXPECT_NEAR(fix.offset_m, kOffset, 1e-6);
  EXPECT_EQ(Localizer(o).solve(ranges, OffsetPrior{0.0, NAN}).status, FixStatus::kInvalidOptions);
}

}  // namespace
}  // namespace uwb::localization
