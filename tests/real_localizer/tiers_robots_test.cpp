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
  std::vector<calibration::AnchorEstimate> no_covariance = maps().product.anchors;
  for (auto& a : no_covariance) a.covariance.setZero();
  const real_data::Run plain = tag_run(tiers(), no_covariance, split());
  print(compare(plain, replay(plain, node_config()), runs().simple_score, split().tags), "product, no map cov.");
}

// The goal (<= 0.8 x the simple fit) is printed, not asserted: on this recording it is
// not met (see print_limits and docs/real_ranges.md). What is asserted: every update fixed, and
// the change of issue #25 makes no tag worse and the worst update's excess over the simple fit
// no larger.
TEST(TiersTags, TheProductAgainstTheSimpleFit) {
  const Runs& r = runs();
  const Comparison now = compare(r.product, r.product_score, r.simple_score, split().tags);
  const Comparison before = compare(r.product, replay(r.product, before_config()), r.simple_score, split().tags);
  print(now);
  print(before, "before #25");
  print_limits();
  EXPECT_EQ(r.product_score.fixed, r.product_score.updates);
  for (std::size_t k = 0; k < now.tags.size(); ++k)
    EXPECT_LE(now.tags[k].product.mean_m, before.tags[k].product.mean_m + 1e-3) << "tag " << now.tags[k].tag;
  EXPECT_LE(now.worse.max_excess_m, before.worse.max_excess_m + 1e-3);
}

// Within the first updates' standard error of the mean (10 updates: ~5 mm here), and the worst
// of them within the rest's 95th percentile. Before issue #25 tag 3's first 10 were 3.6 cm worse.
TEST(TiersTags, TheFirstUpdatesAreNoWorseThanTheRest) {
  const Runs& r = runs();
  for (const TagFigures& t : compare(r.product, r.product_score, r.simple_score, split().tags).tags) {
    EXPECT_LE(t.product.first_mean_m, t.product.rest_mean_m + t.product.first_se_m) << "tag " << t.tag;
    EXPECT_LE(t.product.first_worst_m, t.product.rest_p95_m) << "tag " << t.tag;
  }
}

}  // namespace
}  // namespace uwb::real_data
