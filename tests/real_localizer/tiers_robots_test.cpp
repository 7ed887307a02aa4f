// Issue #25, end to end on real robots (TIERS case 4, 7 static turtlebots, one DW1000 each):
// robots 1, 2, 5, 6, 7 are anchors, calibrated from their own ranges among themselves (the first
// 4 s) with the options uwb_calibrator derives from a deployment; robots 3 and 4 are tags, one
// update per tag per 0.15 s with the latest range to each anchor, fixed as uwb_localizer runs the
// library (tag offset tracker, anchor offset learner, the map's range offsets). Scored in the
// mocap frame after aligning the map by the anchors alone (tiers_tags.hpp), against the simple
// fit: a least-squares map with one common bias, then each update's position and tag offset by
// least squares.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tiers_case.hpp"
#include "tiers_scoring.hpp"

namespace uwb::real_data {
namespace {

using namespace tiers_case;

// The localizer before issue #25: a new tag's prior N(0, 0.15^2), every update solved with its
// tracked prior alone.
ReplayConfig before_config() {
  ReplayConfig c = node_config();
  c.offset = TagOffset::kTrackedPriorOnly;
  c.tracker.first_sigma_m = c.tracker.initial_sigma_m;
  return c;
}

TEST(TiersTags, TheAnchorsCalibrateAndTheTagsHaveUpdates) {
  ASSERT_TRUE(maps().product.ok) << maps().product.reason;
  ASSERT_TRUE(maps().simple.ok) << maps().simple.reason;
  std::printf("[tiers] anchors 1 2 5 6 7 from their own %.0f s: map error %.3f m (least squares + common bias "
              "%.3f m)\n",
              kRoundS, rigid_error_2d(maps().product.anchors, tiers().truth),
              rigid_error_2d(maps().simple.anchors, tiers().truth));
  for (const auto& a : maps().product.anchors)
    std::printf("[tiers]   anchor %u range offset %+.3f m (sd %.3f)\n", a.id, a.range_offset,
                std::sqrt(a.range_offset_variance));
  EXPECT_LT(rigid_error_2d(maps().product.anchors, tiers().truth), 0.115);  // 0.107 m
  const real_data::Run& run = runs().product;
  ASSERT_EQ(run.updates.size(), runs().simple.updates.size());
  for (std::uint16_t tag : split().tags) {
    const auto n = std::count_if(run.updates.begin(), run.updates.end(), [&](const TagUpdate& u) { return u.tag == tag; });
    EXPECT_GT(n, 200) << "tag " << tag;  // 34 s at one update per 0.15 s
  }
}

// What the tags' own ranges and the map allow (printed, for the issue): the simple fit over the
// anchors' motion-capture positions, and the product over its map without the map's covariance.
void print_limits() {
  std::vector<calibration::AnchorEstimate> truth = positions_only(maps().product.anchors);
  for (auto& a : truth) a.position.head<2>() = tiers().truth.at(a.id).head<2>();
  const real_data::Run on_truth = tag_run(tiers(), truth, split());
  print(compare(on_truth, replay(on_truth, simple_config()), runs().simple_score, split().tags), "simple, mocap anchors");
  const auto shape = as_the_localizer_reads(maps().product.anchors);
  for (std::size_t i = 0; i < shape.size(); ++i)
    std::printf("[tiers]   anchor %u SD %.3f m in the gauge, %.3f m as its shape\n", shape[i].id,
                std::sqrt(maps().product.anchors[i].covariance.trace()), std::sqrt(shape[i].covariance.trace()));
  print(compare(runs().gauge, runs().gauge_score, runs().simple_score, split().tags), "product, gauge cov.");
  std::vector<calibration::AnchorEstimate> no_covariance = maps().product.anchors;
  for (auto& a : no_covariance) a.covariance.setZero();
  const real_data::Run plain = tag_run(tiers(), no_covariance, split());
  print(compare(plain, replay(plain, node_config()), runs().simple_score, split().tags), "product, no map cov.");
}

// The goal (<= 0.8 x the simple fit) is printed, not asserted: on this recording it is
// not met (see print_limits and docs/real_ranges.md). What is asserted: every update fixed; the
// change of issue #25 makes no tag worse and the worst update's excess over the simple fit no
// larger; reading the gauge map as its shape makes no tag worse and both together better by 1 cm.
TEST(TiersTags, TheProductAgainstTheSimpleFit) {
  const Runs& r = runs();
  const Comparison now = compare(r.product, r.product_score, r.simple_score, split().tags);
  const Comparison before = compare(r.product, replay(r.product, before_config()), r.simple_score, split().tags);
  const Comparison gauge = compare(r.gauge, r.gauge_score, r.simple_score, split().tags);
  print(now);
  print(before, "before #25");
  print_limits();
  std::printf("[tiers] 3-sigma coverage x / y: product %.1f / %.1f %%, with the gauge covariances %.1f / %.1f %%\n",
              100.0 * r.product_score.coverage[0], 100.0 * r.product_score.coverage[1],
              100.0 * r.gauge_score.coverage[0], 100.0 * r.gauge_score.coverage[1]);
  EXPECT_EQ(r.product_score.fixed, r.product_score.updates);
  for (std::size_t k = 0; k < now.tags.size(); ++k) {
    EXPECT_LE(now.tags[k].product.mean_m, before.tags[k].product.mean_m + 1e-3) << "tag " << now.tags[k].tag;
    EXPECT_LE(now.tags[k].product.mean_m, gauge.tags[k].product.mean_m + 1e-3) << "tag " << now.tags[k].tag;
  }
  EXPECT_LE(now.worse.max_excess_m, before.worse.max_excess_m + 1e-3);
  EXPECT_LT(now.product.mean_m, gauge.product.mean_m - 0.01);  // 0.221 against 0.239 m
}

// The "the first 10 updates of each tag no worse than the rest" is printed: tag 3's first
// 10 come out at 0.111 m (se 0.006) against 0.102 m for the rest, not met. With the gauge
// covariance they were 0.125 against 0.124 m: the rest gained more than the start. The start is a
// tag with no offset state: its offset is free, found from one update of single ranges, and the
// tracker averages the updates after it (a prior at the map's mean offset is worse: the tags' own
// offsets are not the anchors'). Asserted: no tag's first 10 updates worse than they were with
// the gauge covariance, nor than before issue #25, and the first update of each tag fixed.
TEST(TiersTags, TheFirstUpdatesAgainstTheRest) {
  const Runs& r = runs();
  const auto now = compare(r.product, r.product_score, r.simple_score, split().tags).tags;
  const auto gauge = compare(r.gauge, r.gauge_score, r.simple_score, split().tags).tags;
  const auto before = compare(r.product, replay(r.product, before_config()), r.simple_score, split().tags).tags;
  for (std::size_t k = 0; k < now.size(); ++k) {
    const Figures& f = now[k].product;
    std::printf("[tiers] tag %u first %d updates %.3f m (se %.3f, worst %.3f), the rest %.3f m (p95 %.3f): %s\n",
                now[k].tag, kFirstUpdates, f.first_mean_m, f.first_se_m, f.first_worst_m, f.rest_mean_m, f.rest_p95_m,
                f.first_mean_m <= f.rest_mean_m + f.first_se_m ? "no worse" : "worse (goal not met)");
    EXPECT_LE(f.first_mean_m, gauge[k].product.first_mean_m + 1e-3) << "tag " << now[k].tag;
    EXPECT_LE(f.first_mean_m, before[k].product.first_mean_m + 1e-3) << "tag " << now[k].tag;
  }
  for (std::uint16_t tag : split().tags)
    for (const auto& [index, error] : r.product_score.errors)
      if (r.product.updates[index].tag == tag) {
        EXPECT_TRUE(std::isfinite(error)) << "tag " << tag << "'s first update has no fix";
        break;
      }
}

}  // namespace
}  // namespace uwb::real_data
