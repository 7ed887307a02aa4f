// TagPipeline alone, without DDS: maps in, tag updates in, outcomes and counters out; "now" is
// the test's, so the clock-set-back rule is exercised without touching the wall clock.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <thread>
#include <random>
#include <vector>

#include "scenarios.hpp"
#include "uwb/localization/tag_pipeline.hpp"

namespace uwb::localization {
namespace {

using Outcome = UpdateResult::Outcome;

constexpr double kNow = 1.7e9;  // the wall clock the tests pass (s since the epoch)

TagPipelineOptions planar_options() {
  TagPipelineOptions o;
  o.solver.dimensions = 2;
  o.solver.tag_height = 1.0;
  return o;
}

// Six anchors (ids 1..6) of the 2-D layout, surveyed: one of them fixed, so the covariances are
// read as they are.
AnchorMap six_anchor_map(std::uint32_t calibration_id) {
  AnchorMap m;
  m.calibration_id = calibration_id;
  const auto positions = test::anchor_layout(6, 2);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    AnchorMap::Anchor a;
    a.id = static_cast<std::uint16_t>(i + 1);
    a.position = positions[i];
    a.covariance = Eigen::Matrix3d::Identity() * 1e-4;
    a.is_fixed = i == 0;
    m.anchors.push_back(a);
  }
  return m;
}

// The ranges of a tag at `tag` to every anchor of `map`; `long_m`: what each anchor's ranges read
// long (by id, 0 where not given).
TagUpdate update_at(const AnchorMap& map, std::uint16_t tag, double stamp_s, const Eigen::Vector3d& at,
                    const std::vector<double>& long_m = {}) {
  TagUpdate u;
  u.tag = tag;
  u.stamp_s = stamp_s;
  for (const AnchorMap::Anchor& a : map.anchors) {
    const double extra = a.id <= long_m.size() ? long_m[static_cast<std::size_t>(a.id) - 1] : 0.0;
    u.ranges.push_back({a.id, (at - a.position).norm() + a.range_offset_m + extra, 0.05});
  }
  return u;
}

const Eigen::Vector3d kTag(3.0, 4.0, 1.0);

TEST(TagPipeline, NoMapCountsAndFixesNothing) {
  TagPipeline p(planar_options());
  UpdateResult r;
  p.update(update_at(six_anchor_map(1), 0x1A01, kNow, kTag), kNow, r);
  EXPECT_EQ(r.outcome, Outcome::kNoMap);
  EXPECT_EQ(p.stats().tag_updates, 1u);
  EXPECT_EQ(p.stats().no_map, 1u);
  EXPECT_EQ(p.stats().fixes, 0u);
  EXPECT_FALSE(p.has_map());
}

TEST(TagPipeline, FixesAnUpdateOnTheMapInUse) {
  TagPipeline p(planar_options());
  const AnchorMap map = six_anchor_map(7);
  EXPECT_EQ(p.take_map(map, false).kind, MapOutcome::Kind::kTaken);
  UpdateResult r;
  const TagUpdate u = update_at(map, 0x1A01, kNow, kTag);
  p.update(u, kNow, r);
  ASSERT_EQ(r.outcome, Outcome::kFixed);
  EXPECT_TRUE(r.fix.ok);
  EXPECT_EQ(r.calibration_id, 7u);
  EXPECT_NEAR((r.fix.position - kTag).head<2>().norm(), 0.0, 1e-3);
  EXPECT_EQ(r.ranges.size(), 6u);
  p.learn_from(u, r);
  EXPECT_EQ(p.stats().maps, 1u);
  EXPECT_EQ(p.stats().calibration_id, 7u);
  EXPECT_EQ(p.stats().tag_updates, 1u);
  EXPECT_EQ(p.stats().fixes, 1u);
  EXPECT_EQ(p.tags_seen(), 1u);
  ASSERT_TRUE(p.tag_offset(0x1A01));
  EXPECT_EQ(p.tag_offset(0x1A01)->updates, 1u);
}

TEST(TagPipeline, StampRules) {
  TagPipeline p(planar_options());
  const AnchorMap map = six_anchor_map(1);
  p.take_map(map, false);
  UpdateResult r;
  const std::uint16_t tag = 0x1A01;
  p.update(update_at(map, tag, kNow, kTag), kNow, r);
  EXPECT_EQ(r.outcome, Outcome::kFixed);
  // The same update again: repeated.
  p.update(update_at(map, tag, kNow, kTag), kNow, r);
  EXPECT_EQ(r.outcome, Outcome::kStale);
  // Another update with the same stamp (a bridge stamps the lines of one read alike): taken.
  p.update(update_at(map, tag, kNow, kTag + Eigen::Vector3d(0.5, 0, 0)), kNow, r);
  EXPECT_EQ(r.outcome, Outcome::kFixed);
  // Out of order: dropped.
  p.update(update_at(map, tag, kNow - 0.1, kTag), kNow, r);
  EXPECT_EQ(r.outcome, Outcome::kStale);
  // Another tag has its own last stamp.
  p.update(update_at(map, 0x1A02, kNow - 0.1, kTag), kNow, r);
  EXPECT_EQ(r.outcome, Outcome::kFixed);
  // Unstamped updates are always taken.
  p.update(update_at(map, tag, 0.0, kTag), kNow, r);
  EXPECT_EQ(r.outcome, Outcome::kFixed);
  p.update(update_at(map, tag, 0.0, kTag), kNow, r);
  EXPECT_EQ(r.outcome, Outcome::kFixed);
  EXPECT_EQ(p.stats().stale_updates, 2u);
  EXPECT_EQ(p.stats().tag_updates, 7u);
  EXPECT_EQ(p.stats().fixes, 5u);
}

TEST(TagPipeline, ClockSetBackStartsOver) {
  TagPipeline p(planar_options());
  const AnchorMap map = six_anchor_map(1);
  p.take_map(map, false);
  UpdateResult r;
  const std::uint16_t tag = 0x1A01;
  p.update(update_at(map, tag, kNow + 100.0, kTag), kNow + 100.0, r);
  ASSERT_EQ(r.outcome, Outcome::kFixed);
  // The clock goes back 100 s: the last stamp is far ahead of now, so an older update starts over.
  const double now = kNow;
  const double margin = p.options().clock_set_back_s;
  p.update(update_at(map, tag, now, kTag), now, r);
  EXPECT_EQ(r.outcome, Outcome::kFixed);
  // From then on the rules hold against the new stamps.
  p.update(update_at(map, tag, now - 1.0, kTag), now, r);
  EXPECT_EQ(r.outcome, Outcome::kStale);
  // A last stamp ahead of the clock by less than the margin is not a clock set back.
  p.update(update_at(map, tag, now + 0.5 * margin, kTag), now + 0.5 * margin, r);
  EXPECT_EQ(r.outcome, Outcome::kFixed);
  p.update(update_at(map, tag, now + 0.25 * margin, kTag), now, r);
  EXPECT_EQ(r.outcome, Outcome::kStale);
  EXPECT_EQ(p.stats().stale_updates, 2u);
}

TEST(TagPipeline, DuplicateInvalidAndUnknownRanges) {
  TagPipeline p(planar_options());
  const AnchorMap map = six_anchor_map(1);
  p.take_map(map, false);
  TagUpdate u = update_at(map, 0x1A01, kNow, kTag);
  u.ranges.push_back(u.ranges[2]);                                   // anchor 3 again
  u.ranges.push_back({3, u.ranges[2].distance_m + 1.0, 0.05});        // and a third time, other distance
  u.ranges.push_back({42, 5.0, 0.05});                               // not in the map
  u.ranges.push_back({43, 6.0, 0.05});                               // neither
  u.ranges.push_back({4, std::numeric_limits<double>::quiet_NaN(), 0.05});  // invalid
  u.ranges.push_back({5, -1.0, 0.05});                               // invalid
  UpdateResult r;
  p.update(u, kNow, r);
  ASSERT_EQ(r.outcome, Outcome::kFixed);
  EXPECT_EQ(r.ranges.size(), 6u);  // one per anchor of the map, the first of each
  EXPECT_NEAR((r.fix.position - kTag).head<2>().norm(), 0.0, 1e-3);
  EXPECT_EQ(p.stats().duplicate_ranges, 2u);
  EXPECT_EQ(p.stats().unknown_anchor_ranges, 2u);
  EXPECT_EQ(p.stats().invalid_ranges, 2u);
}

TEST(TagPipeline, TooFewAnchorsOfTheMap) {
  TagPipeline p(planar_options());
  const AnchorMap map = six_anchor_map(1);
  p.take_map(map, false);
  TagUpdate u = update_at(map, 0x1A01, kNow, kTag);
  u.ranges.resize(2);
  u.ranges.push_back({42, 5.0, 0.05});
  UpdateResult r;
  p.update(u, kNow, r);
  EXPECT_EQ(r.outcome, Outcome::kTooFewAnchors);
  EXPECT_EQ(p.stats().too_few_anchors, 1u);
  EXPECT_EQ(p.stats().unknown_anchor_ranges, 1u);
  // A stale update's unknown anchors are not counted (it is dropped before).
  p.update(u, kNow, r);
  EXPECT_EQ(r.outcome, Outcome::kStale);
  EXPECT_EQ(p.stats().unknown_anchor_ranges, 1u);
}

TEST(TagPipeline, OutlierLeftOutIsCounted) {
  TagPipelineOptions o = planar_options();
  o.tag_offsets.initial_sigma_m = 0.0;  // no tag offset: a plain solve
  TagPipeline p(o);
  AnchorMap map;
  map.calibration_id = 1;
  const auto positions = test::anchor_layout(8, 2);
  for (std::size_t i = 0; i < positions.size(); ++i)
    map.anchors.push_back({static_cast<std::uint16_t>(i + 1), positions[i], Eigen::Matrix3d::Zero(), true, 0.0, 0.0});
  p.take_map(map, false);
  TagUpdate u = update_at(map, 0x1A01, kNow, kTag);
  u.ranges[4].distance_m += 3.0;  // NLOS
  UpdateResult r;
  p.update(u, kNow, r);
  ASSERT_EQ(r.outcome, Outcome::kFixed);
  ASSERT_TRUE(r.fix.rejected_anchor_id);
  EXPECT_EQ(*r.fix.rejected_anchor_id, 5u);
  EXPECT_EQ(p.stats().outliers_rejected, 1u);
  // Without the tag offset nothing is learnt.
  const LearnOutcome learnt = p.learn_from(u, r);
  EXPECT_FALSE(learnt.anchor_offsets_learnt);
  EXPECT_FALSE(learnt.tag_offset_report);
}

TEST(TagPipeline, RefusedMapsKeepTheMapInUse) {
  TagPipeline p(planar_options());
  const AnchorMap good = six_anchor_map(3);
  ASSERT_EQ(p.take_map(good, false).kind, MapOutcome::Kind::kTaken);

  std::vector<AnchorMap> bad(5, six_anchor_map(4));
  bad[0].anchors.clear();
  bad[1].anchors[3].id = bad[1].anchors[1].id;
  bad[2].anchors[2].position.y() = std::numeric_limits<double>::quiet_NaN();
  bad[3].anchors[0].covariance(1, 2) = std::numeric_limits<double>::infinity();
  bad[4].anchors[5].range_offset_variance_m2 = -0.01;
  const char* why[] = {"it has no anchors", "anchor 2 appears twice", "anchor 3 has a non-finite position",
                       "anchor 1 has a non-finite covariance",
                       "anchor 6 has a non-finite range offset or a negative variance"};
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const MapOutcome out = p.take_map(bad[i], i % 2 == 0);
    EXPECT_EQ(out.kind, MapOutcome::Kind::kRefused) << i;
    EXPECT_EQ(out.problem, why[i]) << i;
  }
  EXPECT_EQ(p.stats().maps_refused, 5u);
  EXPECT_EQ(p.stats().maps, 1u);
  EXPECT_EQ(p.stats().calibration_id, 3u);
  UpdateResult r;
  p.update(update_at(good, 0x1A01, kNow, kTag), kNow, r);
  ASSERT_EQ(r.outcome, Outcome::kFixed);
  EXPECT_EQ(r.calibration_id, 3u);
  EXPECT_NEAR((r.fix.position - kTag).head<2>().norm(), 0.0, 1e-3);
}

TEST(TagPipeline, StalePropagatedMapIsIgnored) {
  TagPipeline p(planar_options());
  p.take_map(six_anchor_map(5), false);
  // The propagated map of calibration 4, arriving after map 5: older than the map in use.
  AnchorMap old = six_anchor_map(4);
  for (auto& a : old.anchors) a.position.x() += 1.0;
  EXPECT_EQ(p.take_map(old, true).kind, MapOutcome::Kind::kStale);
  EXPECT_EQ(p.stats().stale_propagated_maps, 1u);
  EXPECT_EQ(p.stats().propagated_maps, 0u);
  EXPECT_EQ(p.map_calibration_id(), 5u);
  UpdateResult r;
  p.update(update_at(six_anchor_map(5), 0x1A01, kNow, kTag), kNow, r);
  ASSERT_EQ(r.outcome, Outcome::kFixed);
  EXPECT_NEAR((r.fix.position - kTag).head<2>().norm(), 0.0, 1e-3);

  // The propagated map of calibration 5 is taken; the received map's id stays the counter's.
  AnchorMap moved = six_anchor_map(5);
  for (auto& a : moved.anchors) a.position.x() += 1.0;
  EXPECT_EQ(p.take_map(moved, true).kind, MapOutcome::Kind::kTaken);
  EXPECT_EQ(p.stats().propagated_maps, 1u);
  p.update(update_at(moved, 0x1A01, kNow + 0.1, kTag), kNow, r);
  ASSERT_EQ(r.outcome, Outcome::kFixed);
  EXPECT_NEAR((r.fix.position - kTag).head<2>().norm(), 0.0, 1e-3);

  // A received map older than the one in use is taken all the same, and says so.
  const MapOutcome older = p.take_map(six_anchor_map(2), false);
  EXPECT_EQ(older.kind, MapOutcome::Kind::kTaken);
  ASSERT_TRUE(older.older_than);
  EXPECT_EQ(*older.older_than, 5u);
  EXPECT_EQ(p.stats().calibration_id, 2u);
}

// The map in the paper's gauge (anchor 1 at the origin, anchor 2 on +x) with the covariances a
// calibrator states: those of anchors moved by independent errors and put into the gauge.
AnchorMap gauge_map(std::uint32_t calibration_id) {
  AnchorMap m = six_anchor_map(calibration_id);
  const auto frame = [](std::vector<Eigen::Vector3d> p) {
    const Eigen::Vector3d origin = p[0];
    for (auto& x : p) x.head<2>() -= origin.head<2>();
    const double a = std::atan2(p[1].y(), p[1].x()), c = std::cos(a), s = std::sin(a);
    for (auto& x : p) x.head<2>() = Eigen::Vector2d(c * x.x() + s * x.y(), -s * x.x() + c * x.y());
    return p;
  };
  std::vector<Eigen::Vector3d> truth;
  for (const auto& a : m.anchors) truth.push_back(a.position);
  const auto in_gauge = frame(truth);
  std::vector<Eigen::Matrix3d> sum(truth.size(), Eigen::Matrix3d::Zero());
  std::mt19937 rng(7);
  std::normal_distribution<double> error(0.0, 0.05);
  const int draws = 4000;
  for (int k = 0; k < draws; ++k) {
    auto moved = truth;
    for (auto& x : moved) x.head<2>() += Eigen::Vector2d(error(rng), error(rng));
    const auto g = frame(moved);
    for (std::size_t j = 0; j < g.size(); ++j) sum[j] += (g[j] - in_gauge[j]) * (g[j] - in_gauge[j]).transpose();
  }
  for (std::size_t j = 0; j < m.anchors.size(); ++j) {
    Eigen::Matrix3d c = sum[j] / draws;
    c = (c.array().abs() < 1e-12).select(0.0, c);  // what the gauge fixes: exactly 0
    m.anchors[j].position = in_gauge[j];
    m.anchors[j].covariance = c;
    m.anchors[j].is_fixed = false;
  }
  return m;
}

TEST(TagPipeline, GaugeMapIsReadAsItsShape) {
  TagPipeline p(planar_options());
  const AnchorMap m = gauge_map(1);
  const MapOutcome out = p.take_map(m, false);
  EXPECT_EQ(out.kind, MapOutcome::Kind::kTaken);
  EXPECT_TRUE(out.read_as_shape);
  // The far anchors' SD is mostly the frame's direction, which no range sees.
  EXPECT_GT(out.largest_sd_before_m, 1.5 * out.largest_sd_after_m);
  UpdateResult r;
  p.update(update_at(m, 0x1A01, kNow, kTag), kNow, r);
  EXPECT_EQ(r.outcome, Outcome::kFixed);
  EXPECT_FALSE(p.take_map(six_anchor_map(2), false).read_as_shape);  // one anchor fixed
}

// Learns the anchors' offsets from a tag moving over the room, anchor 3's ranges reading
// `long3_m` long; returns the stamp after the last update.
double learn_walk(TagPipeline& p, const AnchorMap& map, double stamp_s, double long3_m, int updates) {
  UpdateResult r;
  for (int k = 0; k < updates; ++k) {
    const Eigen::Vector3d at(1.5 + 7.0 * (k % 8) / 7.0, 2.0 + 6.0 * ((k / 8) % 5) / 4.0, 1.0);
    const TagUpdate u = update_at(map, 0x1A01, stamp_s, at, {0.0, 0.0, long3_m});
    p.update(u, stamp_s, r);
    EXPECT_EQ(r.outcome, Outcome::kFixed);
    p.learn_from(u, r);
    stamp_s += 0.1;
  }
  return stamp_s;
}

double learnt_offset(TagPipeline& p, std::uint16_t anchor, double stamp_s) {
  for (const auto& [id, e] : p.anchor_offset_report(stamp_s))
    if (id == anchor) return e.offset_m;
  return std::numeric_limits<double>::quiet_NaN();
}

TEST(TagPipeline, NewOffsetsKeepWhatWasLearnt) {
  TagPipeline p(planar_options());
  const AnchorMap first = six_anchor_map(1);
  p.take_map(first, false);
  double stamp = learn_walk(p, first, kNow, 0.15, 200);
  const std::uint64_t learnt = p.stats().anchor_offset_fixes;
  ASSERT_GT(learnt, 100u);
  const double before = learnt_offset(p, 3, stamp);
  EXPECT_GT(before, 0.08);  // anchor 3 reads long (a deviation from the anchors' mean)

  // A new calibration of the same anchors carries anchor 3's offset: what was learnt is kept,
  // re-expressed about the new offsets, so anchor 3 is no longer learnt as reading long.
  AnchorMap second = six_anchor_map(2);
  second.anchors[2].range_offset_m = 0.15;
  second.anchors[2].range_offset_variance_m2 = 0.02 * 0.02;
  for (auto& a : second.anchors) a.position.y() += 0.01;  // and moved a little
  const MapOutcome out = p.take_map(second, false);
  EXPECT_EQ(out.kind, MapOutcome::Kind::kTaken);
  EXPECT_FALSE(out.learnt_dropped);
  EXPECT_EQ(p.stats().anchor_offset_fixes, learnt);
  const double after = learnt_offset(p, 3, stamp);
  ASSERT_FALSE(std::isnan(after));
  EXPECT_LT(std::abs(after), 0.03);
  // The map's offset now reads the ranges right: the learner goes on from what it had.
  stamp = learn_walk(p, second, stamp, 0.0, 50);
  EXPECT_GT(p.stats().anchor_offset_fixes, learnt);

  // Another anchor set: what was learnt about the old one is dropped, and said so.
  AnchorMap third = six_anchor_map(3);
  third.anchors.pop_back();
  const std::uint64_t before_drop = p.stats().anchor_offset_fixes;
  const MapOutcome dropped = p.take_map(third, false);
  ASSERT_TRUE(dropped.learnt_dropped);
  EXPECT_EQ(*dropped.learnt_dropped, before_drop);
  EXPECT_EQ(p.stats().anchor_offset_fixes, 0u);
}

TEST(TagPipeline, ReportsAreDueOncePerPeriod) {
  TagPipeline p(planar_options());
  const AnchorMap map = six_anchor_map(1);
  p.take_map(map, false);
  UpdateResult r;
  int tag_reports = 0, anchor_reports = 0;
  double stamp = kNow;
  for (int k = 0; k < 700; ++k, stamp += 0.1) {  // 70 s
    const Eigen::Vector3d at(1.5 + 0.8 * (k % 8), 2.0 + 1.2 * ((k / 8) % 5), 1.0);
    const TagUpdate u = update_at(map, 0x1A01, stamp, at);
    p.update(u, stamp, r);
    ASSERT_EQ(r.outcome, Outcome::kFixed);
    const LearnOutcome learnt = p.learn_from(u, r);
    tag_reports += learnt.tag_offset_report ? 1 : 0;
    anchor_reports += learnt.anchor_offsets_report_due ? 1 : 0;
  }
  EXPECT_EQ(tag_reports, 3);  // at 0, 30 and 60 s
  EXPECT_EQ(anchor_reports, 3);
  EXPECT_EQ(p.anchor_offset_report(stamp).size(), 6u);
}

// As the node uses it: maps (prepared outside the lock) on one thread, tag updates on another,
// one mutex around the pipeline. Every update is fixed on one of the maps, and counted once.
TEST(TagPipeline, MapsAndUpdatesFromTwoThreadsUnderOneMutex) {
  TagPipeline p(planar_options());
  std::mutex mutex;
  p.take_map(six_anchor_map(1), false);
  const int kUpdates = 2000;
  std::thread maps([&] {
    for (std::uint32_t id = 2; id < 200; ++id) {
      AnchorMap m = six_anchor_map(id);
      m.anchors[id % 6].range_offset_m = 0.01 * (id % 5);  // other offsets: re-expressed, not dropped
      if (id % 50 == 0) m.anchors.pop_back();              // now and then another anchor set
      PreparedMap prepared = TagPipeline::prepare_map(m);
      std::lock_guard<std::mutex> lock(mutex);
      p.take_map(std::move(prepared), id % 3 == 0);
    }
  });
  UpdateResult r;
  int fixed = 0;
  for (int k = 0; k < kUpdates; ++k) {
    const TagUpdate u = update_at(six_anchor_map(1), static_cast<std::uint16_t>(k % 4), kNow + 0.01 * k, kTag);
    std::lock_guard<std::mutex> lock(mutex);
    p.update(u, kNow, r);
    if (r.outcome == Outcome::kFixed) {
      ++fixed;
      p.learn_from(u, r);
    }
  }
  maps.join();
  EXPECT_EQ(fixed, kUpdates);
  EXPECT_EQ(p.stats().tag_updates, static_cast<std::uint64_t>(kUpdates));
  EXPECT_EQ(p.stats().maps + p.stats().propagated_maps, 199u);
}

TEST(TagPipeline, RefusesUnusableOptions) {
  TagPipelineOptions o = planar_options();
  o.solver.dimensions = 4;
  EXPECT_THROW(TagPipeline{o}, std::invalid_argument);
  o = planar_options();
  o.anchor_offsets.prior_sigma_m = -1.0;
  EXPECT_THROW(TagPipeline{o}, std::invalid_argument);
}

}  // namespace
}  // namespace uwb::localization
