#include "uwb/localization/tag_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <utility>

#include "uwb/localization/shape_covariance.hpp"

namespace uwb::localization {

std::string map_problem(const AnchorMap& map) {
  if (map.anchors.empty()) return "it has no anchors";
  std::set<std::uint16_t> ids;
  for (const AnchorMap::Anchor& a : map.anchors) {
    const std::string anchor = "anchor " + std::to_string(a.id);
    if (!ids.insert(a.id).second) return anchor + " appears twice";
    if (!a.position.allFinite()) return anchor + " has a non-finite position";
    if (!a.covariance.allFinite()) return anchor + " has a non-finite covariance";
    if (!std::isfinite(a.range_offset_m) || !std::isfinite(a.range_offset_variance_m2) ||
        a.range_offset_variance_m2 < 0.0)
      return anchor + " has a non-finite range offset or a negative variance";
  }
  return {};
}

namespace {

// The anchors' covariances as fixes take them: a map in the calibration's gauge (no fixed anchor)
// is read as its shape (shape_covariance.hpp), any other as it is.
std::vector<Eigen::Matrix3d> anchor_covariances(const AnchorMap& map, MapOutcome& outcome) {
  std::vector<MapAnchor> anchors;
  anchors.reserve(map.anchors.size());
  for (const AnchorMap::Anchor& a : map.anchors) anchors.push_back({a.position, a.covariance, a.is_fixed});
  auto shape = shape_covariances(anchors);
  if (!shape) {
    std::vector<Eigen::Matrix3d> as_given;
    as_given.reserve(anchors.size());
    for (const auto& a : anchors) as_given.push_back(a.covariance);
    return as_given;
  }
  outcome.read_as_shape = true;
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    outcome.largest_sd_before_m = std::max(outcome.largest_sd_before_m, std::sqrt(anchors[i].covariance.trace()));
    outcome.largest_sd_after_m = std::max(outcome.largest_sd_after_m, std::sqrt((*shape)[i].trace()));
  }
  return *shape;
}

}  // namespace

TagPipeline::TagPipeline(const TagPipelineOptions& options)
    : options_(options),
      solver_(options.solver),
      tag_offsets_(options.tag_offsets),
      anchor_offsets_(options.anchor_offsets) {
  if (const char* why = validate_options(solver_.options()))
    throw std::invalid_argument(std::string("localizer options: ") + why);
  if (const char* why = validate_anchor_offset_options(anchor_offsets_.options()))
    throw std::invalid_argument(std::string("anchor offset learner options: ") + why);
}

PreparedMap TagPipeline::prepare_map(const AnchorMap& map) {
  PreparedMap prepared;
  prepared.calibration_id = map.calibration_id;
  prepared.outcome.problem = map_problem(map);
  if (!prepared.outcome.problem.empty()) {
    prepared.outcome.kind = MapOutcome::Kind::kRefused;
    return prepared;
  }
  const std::vector<Eigen::Matrix3d> covariances = anchor_covariances(map, prepared.outcome);
  prepared.anchors.reserve(map.anchors.size());
  prepared.offsets.reserve(map.anchors.size());
  for (std::size_t i = 0; i < map.anchors.size(); ++i) {
    const AnchorMap::Anchor& a = map.anchors[i];
    AnchorRange ref;
    ref.anchor_id = a.id;
    ref.anchor_position = a.position;
    ref.anchor_covariance = covariances[i];
    ref.range_offset_m = a.range_offset_m;
    ref.range_offset_variance_m2 = a.range_offset_variance_m2;
    prepared.anchors[a.id] = ref;
    prepared.offsets.push_back({a.id, a.range_offset_m, a.range_offset_variance_m2});
  }
  return prepared;
}

MapOutcome TagPipeline::take_map(PreparedMap map, bool propagated) {
  MapOutcome outcome = std::move(map.outcome);
  if (outcome.kind == MapOutcome::Kind::kRefused) {
    ++stats_.maps_refused;
    return outcome;
  }
  const bool older = has_map_ && map.calibration_id < map_calibration_id_;
  if (propagated && older) {
    // The calibrator publishes the propagated map of calibration k only after map k; one that
    // arrives after map k+1 (the two topics are not ordered) is older than what is in use.
    ++stats_.stale_propagated_maps;
    outcome.kind = MapOutcome::Kind::kStale;
    return outcome;
  }
  // A received map older than the one in use is still the newest received: taken.
  if (!propagated && older) outcome.older_than = map_calibration_id_;
  anchors_ = std::move(map.anchors);
  set_learner_map(map.offsets, outcome);
  map_offsets_ = std::move(map.offsets);
  has_map_ = true;
  map_calibration_id_ = map.calibration_id;
  if (propagated) {
    ++stats_.propagated_maps;
  } else {
    ++stats_.maps;
    stats_.calibration_id = map.calibration_id;
  }
  return outcome;
}

// Every map goes to the anchor offset learner: it re-expresses what it learnt about new offsets
// of the same anchors and drops it only when the anchor set changes.
void TagPipeline::set_learner_map(const std::vector<AnchorOffsetLearner::MapAnchor>& offsets, MapOutcome& outcome) {
  if (!options_.learn_anchor_offsets) return;
  const std::uint64_t learnt = anchor_offsets_.fixes_learnt();
  if (anchor_offsets_.set_map(offsets)) outcome.learnt_dropped = learnt;
  stats_.anchor_offset_fixes = anchor_offsets_.fixes_learnt();
}

// The map's view of the ranges: usable distances, one per anchor, to anchors of the map. Counts
// the invalid and repeated ranges; returns the ranges to anchors not in the map.
std::uint64_t TagPipeline::collect_ranges(const TagUpdate& update, UpdateResult& result) {
  result.ranges.clear();
  result.seen.clear();  // a handful of anchors: a search beats a tree's allocations
  std::uint64_t unknown = 0;
  for (const TagRange& range : update.ranges) {
    if (!usable_distance(range.distance_m, solver_.options())) {
      ++stats_.invalid_ranges;
      continue;
    }
    if (std::find(result.seen.begin(), result.seen.end(), range.responder) != result.seen.end()) {
      ++stats_.duplicate_ranges;
      continue;
    }
    result.seen.push_back(range.responder);
    const auto it = anchors_.find(range.responder);
    if (it == anchors_.end()) {
      ++unknown;
      continue;
    }
    AnchorRange in = it->second;
    in.distance_m = range.distance_m;
    in.stddev_m = range.stddev_m;
    result.ranges.push_back(in);
  }
  return unknown;
}

namespace {

bool same_ranges(const std::vector<std::pair<std::uint16_t, double>>& last, const std::vector<TagRange>& ranges) {
  if (last.size() != ranges.size()) return false;
  for (std::size_t i = 0; i < ranges.size(); ++i)
    if (last[i].first != ranges[i].responder || last[i].second != ranges[i].distance_m) return false;
  return true;
}

}  // namespace

// Out of order or repeated: an update before the tag's last one, or the same update again. Two
// different updates may share a stamp (a bridge stamps the lines of one read() alike). A last
// stamp far ahead of the clock means the clock was set back: start over. An unstamped update is
// always taken.
bool TagPipeline::take_stamp(const TagUpdate& update, double now_s) {
  if (!(update.stamp_s > 0.0)) return true;
  LastUpdate& last = last_update_[update.tag];
  const bool older = update.stamp_s < last.stamp_s;
  const bool repeated = update.stamp_s == last.stamp_s && same_ranges(last.ranges, update.ranges);
  const bool set_back = last.stamp_s >= now_s + options_.clock_set_back_s;
  if ((older || repeated) && !set_back) {
    ++stats_.stale_updates;
    return false;
  }
  last.stamp_s = update.stamp_s;
  last.ranges.clear();  // keeps its capacity: no allocation per update
  for (const TagRange& range : update.ranges) last.ranges.emplace_back(range.responder, range.distance_m);
  return true;
}

void TagPipeline::update(const TagUpdate& update, double now_s, UpdateResult& result) {
  ++stats_.tag_updates;
  result.fix = Fix{};
  result.ranges.clear();
  if (!has_map_) {
    ++stats_.no_map;
    result.outcome = UpdateResult::Outcome::kNoMap;
    return;
  }
  result.calibration_id = map_calibration_id_;
  const std::uint64_t unknown = collect_ranges(update, result);
  if (!take_stamp(update, now_s)) {
    result.outcome = UpdateResult::Outcome::kStale;
    return;
  }
  stats_.unknown_anchor_ranges += unknown;
  if (result.ranges.size() < 3) {
    ++stats_.too_few_anchors;
    result.outcome = UpdateResult::Outcome::kTooFewAnchors;
    return;
  }
  if (!learns()) {
    result.fix = solver_.solve(result.ranges);
  } else {
    const OffsetPrior prior = tag_offsets_.prior(update.tag, update.stamp_s);
    // The learnt anchor offsets go onto the map's (with their variance) for this solve.
    if (options_.learn_anchor_offsets) anchor_offsets_.apply(result.ranges, update.stamp_s);
    // A tag's first update, or one whose ranges contradict its tracked offset, has the offset
    // found from its own ranges.
    result.fix = solve_tracked(solver_, options_.tag_offsets, result.ranges, prior);
  }
  if (!result.fix.ok) {
    ++stats_.unsolved;
    result.outcome = UpdateResult::Outcome::kUnsolved;
    return;
  }
  if (result.fix.rejected_anchor_id) ++stats_.outliers_rejected;
  ++stats_.fixes;
  result.outcome = UpdateResult::Outcome::kFixed;
}

LearnOutcome TagPipeline::learn_from(const TagUpdate& update, const UpdateResult& result) {
  LearnOutcome out;
  if (!learns() || result.outcome != UpdateResult::Outcome::kFixed) return out;
  const double stamp_s = update.stamp_s;
  if (options_.learn_anchor_offsets &&
      anchor_offsets_.learn(update.tag, stamp_s, result.ranges, result.fix, solver_.options())) {
    out.anchor_offsets_learnt = true;
    stats_.anchor_offset_fixes = anchor_offsets_.fixes_learnt();
    if (!(stamp_s - anchor_offsets_reported_s_ < options_.report_period_s && stamp_s >= anchor_offsets_reported_s_)) {
      anchor_offsets_reported_s_ = stamp_s;
      out.anchor_offsets_report_due = true;
    }
  }
  if (!tag_offsets_.update(update.tag, stamp_s, result.fix, solver_.options().dimensions)) return out;
  double& reported = tag_offset_reported_s_[update.tag];
  if (stamp_s - reported >= options_.report_period_s || stamp_s < reported) {
    reported = stamp_s;
    out.tag_offset_report = tag_offsets_.state(update.tag);
  }
  return out;
}

std::vector<std::pair<std::uint16_t, AnchorOffsetLearner::Estimate>> TagPipeline::anchor_offset_report(double stamp_s) {
  std::vector<std::pair<std::uint16_t, AnchorOffsetLearner::Estimate>> out;
  if (!options_.learn_anchor_offsets) return out;
  for (const AnchorOffsetLearner::MapAnchor& a : map_offsets_)
    if (const auto e = anchor_offsets_.estimate(a.id, stamp_s)) out.emplace_back(a.id, *e);
  return out;
}

}  // namespace uwb::localization
