#include "uwb/localizer_node/localizer_node.hpp"
#include "uwb/localizer_node/localizer_health.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "uwb/dds/convert.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/tag_shard_filter.hpp"
#include "uwb/dds/topics.hpp"
#include "uwb/localization/shape_covariance.hpp"

namespace uwb::localizer_node {

namespace msg = uwb_msgs::msg;

struct LocalizerNode::Map {
  uint32_t calibration_id = 0;
  std::unordered_map<uint16_t, localization::AnchorRange> anchors;  // id -> position, covariance
};

namespace {

// Why a map cannot be used (empty when it can): a map from a faulty publisher must not replace
// the good one in use.
std::string map_problem(const msg::AnchorMap& m) {
  if (m.anchors().empty()) return "it has no anchors";
  std::set<uint16_t> ids;
  for (const msg::Anchor& a : m.anchors()) {
    if (!ids.insert(a.id()).second) return "anchor " + std::to_string(a.id()) + " appears twice";
    const auto& p = a.position();
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      return "anchor " + std::to_string(a.id()) + " has a non-finite position";
    for (double v : a.covariance())
      if (!std::isfinite(v)) return "anchor " + std::to_string(a.id()) + " has a non-finite covariance";
    if (!std::isfinite(a.range_offset()) || !std::isfinite(a.range_offset_variance()) ||
        a.range_offset_variance() < 0.0)
      return "anchor " + std::to_string(a.id()) + " has a non-finite range offset or a negative variance";
  }
  return {};
}

// The anchors' covariances as fixes take them: a map in the calibration's gauge (no fixed anchor)
// is read as its shape (uwb/localization/shape_covariance.hpp), any other as it is.
std::vector<Eigen::Matrix3d> anchor_covariances(const msg::AnchorMap& m) {
  std::vector<localization::MapAnchor> anchors;
  for (const msg::Anchor& a : m.anchors())
    anchors.push_back({dds::to_vector(a.position()), dds::from_row_major(a.covariance()), a.is_fixed()});
  auto shape = localization::shape_covariances(anchors);
  if (!shape) {
    std::vector<Eigen::Matrix3d> as_given;
    for (const auto& a : anchors) as_given.push_back(a.covariance);
    return as_given;
  }
  double before = 0.0, after = 0.0;
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    before = std::max(before, std::sqrt(anchors[i].covariance.trace()));
    after = std::max(after, std::sqrt((*shape)[i].trace()));
  }
  spdlog::info("anchor map {} is in the calibration's gauge: its covariances are read as the map's shape "
               "(largest anchor SD {:.3f} m -> {:.3f} m)",
               m.calibration_id(), before, after);
  return *shape;
}

}  // namespace

localization::Options solver_options(const config::Deployment& deployment) {
  localization::Options o;
  o.dimensions = deployment.localizer.dimensions;
  o.tag_height = deployment.localizer.tag_height;
  // The contract wants a fix for every update with 3 usable anchors: where the mirror image fits
  // as well (a near-planar map used in 3-D), publish the better one with a covariance widened to
  // cover both rather than nothing. Exactly unobservable geometry still gives no fix.
  o.refuse_ambiguous = false;
  // Real ranges err by a per-pair systematic error on top of their sample noise (range_model);
  // NLOS only lengthens a range, so only a long one is left out as an outlier.
  o.systematic_sigma_m = deployment.range_model.systematic_sigma_m;
  o.outliers_long_only = true;
  // A missed NLOS range costs metres, a good range left out a few percent of accuracy: test at a
  // 1 % false alarm (the library's default is 0.1 %). On the LIAS run 5 of 3000 updates then
  // leave a range out; 3-D, 6 anchors, one range +1..+3 m: RMSE 1.50 instead of 1.60 x the bound.
  o.outlier_false_alarm = 0.01;
  o.height_prior_sigma_m = deployment.localizer.height_prior_sigma_m;
  return o;
}

localization::TagOffsetOptions tag_offset_options(const config::Deployment& deployment) {
  localization::TagOffsetOptions o;
  // A tag's offset spreads about 2.5 device offsets (its own delay and the anchors' part not in
  // the map; 0.15 m with offset_sigma_m = 0.06). offset_sigma_m = 0 turns the estimate off.
  o.initial_sigma_m = 2.5 * deployment.range_model.offset_sigma_m;
  o.floor_sigma_m = std::min(o.floor_sigma_m, o.initial_sigma_m);
  return o;
}

localization::AnchorOffsetOptions anchor_offset_options(const config::Deployment& deployment) {
  localization::AnchorOffsetOptions o;
  // The anchors' offsets about their common value spread offset_sigma_m; the pair error that a
  // standing tag cannot average away is the systematic floor.
  o.prior_sigma_m = deployment.range_model.offset_sigma_m;
  o.systematic_sigma_m = deployment.range_model.systematic_sigma_m;
  return o;
}

namespace {

// A shard's reader takes only its share of /uwb/ranges: the writers filter for it.
std::optional<dds::ContentFilter> shard_filter(int shard, int shards) {
  if (shard < 0 || shard >= shards)
    throw std::invalid_argument(fmt::format("--shard {}: localizer.shards is {}, so the shard must be in 0..{}", shard,
                                            shards, shards - 1));
  if (shards == 1) return std::nullopt;
  return dds::ContentFilter{dds::kTagShardFilterClass, dds::kTagShardExpression,
                            dds::tag_shard_filter_parameters(shard, dds::all_shards(shards))};
}

// How long a shard that starts counts the shards it has not heard from as alive (ShardView).
constexpr std::chrono::milliseconds kShardGrace{1500};

}  // namespace

LocalizerNode::LocalizerNode(dds::Participant& participant, const config::Deployment& deployment, int shard)
    : participant_(participant),
      network_(deployment.network),
      solver_(solver_options(deployment)),
      shard_(shard),
      shards_(deployment.localizer.shards),
      shards_alive_(dds::all_shards(deployment.localizer.shards)),
      handover_(shard, deployment.localizer.shards),
      offsets_(tag_offset_options(deployment)),
      learn_anchor_offsets_(deployment.range_model.offset_sigma_m > 0.0),
      anchor_offsets_(learn_anchor_offsets_ ? anchor_offset_options(deployment)
                                            : localization::AnchorOffsetOptions{}),
      fix_writer_(participant, dds::kTags),
      pose_writers_(participant),
      tag_tf_(deployment.tf.tags ? std::make_unique<TagTf>(participant, deployment) : nullptr),
      map_reader_(participant, dds::kAnchors, [this](const msg::AnchorMap& m) { on_map(m, false); }),
      // On the receive thread: a fix is a few microseconds of CPU and non-blocking writes, and the
      // hand-off to a worker would cost more than the fix (issue #19).
      range_reader_(participant, dds::kRanges, [this](const msg::RangeArray& r) { on_ranges(r); },
                    dds::Delivery::InListener, shard_filter(shard, deployment.localizer.shards)) {
  if (const char* why = localization::validate_options(solver_.options()))
    throw std::invalid_argument(std::string("localizer options: ") + why);
  if (const char* why = localization::validate_anchor_offset_options(anchor_offsets_.options()))
    throw std::invalid_argument(std::string("anchor offset learner options: ") + why);
  if (deployment.localizer.use_propagated_map)
    propagated_reader_ = std::make_unique<dds::Reader<msg::AnchorMapPubSubType>>(
        participant, dds::kAnchorsPropagated, [this](const msg::AnchorMap& m) { on_map(m, true); });
  if (shards_ > 1) {
    auto sharding = std::make_unique<ShardServing>(participant, network_, shard_, shards_, kShardGrace, handover_,
                                                   [this](dds::ShardMask alive) { on_shards_alive(alive); });
    std::lock_guard<std::mutex> lock(mutex_);  // on_map() reads sharding_ under it
    sharding_ = std::move(sharding);
    if (map_) sharding_->ready();  // the map came first
  }
  diagnostics_ = std::make_unique<dds::DiagnosticsPublisher>(participant, network_, [this] { return diagnostics(); });
}

void LocalizerNode::on_shards_alive(dds::ShardMask alive) {
  shards_alive_.store(alive, std::memory_order_relaxed);
  if (!range_reader_.set_filter_parameters(dds::tag_shard_filter_parameters(shard_, alive)))
    spdlog::error("shard {}: the /uwb/ranges filter refused shards {}", shard_, dds::shard_list(alive));
  const dds::ShardMask gone = dds::all_shards(shards_) & ~alive;
  spdlog::info("shard {} of {}: serving with shards {}{}", shard_, shards_, dds::shard_list(alive),
               gone == 0 ? std::string(" (all)")
                         : fmt::format("; taking its part of the tags of shards {} (gone)", dds::shard_list(gone)));
}

std::vector<dds::Diagnostic> LocalizerNode::diagnostics() {
  LocalizerFacts f;
  f.network = network_;
  f.now = stats();
  f.before = diagnosed_;
  const auto now = std::chrono::steady_clock::now();
  f.period_s = std::chrono::duration<double>(now - diagnosed_at_).count();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    f.has_map = map_ != nullptr;
    f.tags = last_update_.size();
  }
  f.shard = shard_;
  f.shards = shards_;
  f.shards_alive = shards_alive_.load(std::memory_order_relaxed);
  diagnosed_ = f.now;
  diagnosed_at_ = now;
  return {localizer_health(f)};
}

LocalizerNode::~LocalizerNode() {
  // The shards' thread first, while the range reader it re-filters still exists; no map reaches it
  // after this (on_map() takes sharding_ under mutex_).
  std::unique_ptr<ShardServing> sharding;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sharding = std::move(sharding_);
  }
}

Stats LocalizerNode::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stats s = stats_;
  s.anchor_offset_fixes = anchor_offset_fixes_.load();
  return s;
}

void LocalizerNode::set_learner_map(
    const std::vector<localization::AnchorOffsetLearner::MapAnchor>& anchors, uint32_t calibration_id) {
  if (!learn_anchor_offsets_) return;
  std::lock_guard<std::mutex> lock(offset_mutex_);
  const uint64_t learnt = anchor_offsets_.fixes_learnt();
  if (!anchor_offsets_.set_map(anchors)) return;
  map_anchor_ids_.clear();
  for (const auto& a : anchors) map_anchor_ids_.push_back(a.id);
  anchor_offset_fixes_ = 0;
  spdlog::info("anchor map {}: anchors or their range offsets changed; the anchor offsets learnt "
               "from {} fixes are dropped",
               calibration_id, learnt);
}

void LocalizerNode::log_anchor_offsets(double stamp_s) {
  if (stamp_s - anchor_offsets_logged_s_ < kOffsetLogPeriodS && stamp_s >= anchor_offsets_logged_s_) return;
  anchor_offsets_logged_s_ = stamp_s;
  std::string line;
  for (uint16_t id : map_anchor_ids_) {
    if (const auto e = anchor_offsets_.estimate(id, stamp_s))
      line += fmt::format(" {}: {:+.3f} (sd {:.3f})", id, e->offset_m, std::sqrt(e->variance_m2));
  }
  spdlog::info("learnt anchor range offsets from {} fixes, m:{}", anchor_offsets_.fixes_learnt(), line);
}

void LocalizerNode::on_map(const msg::AnchorMap& m, bool propagated) {
  if (const std::string why = map_problem(m); !why.empty()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.maps_refused;
    }
    spdlog::warn("anchor map {} refused: {}; keeping the map in use", m.calibration_id(), why);
    return;
  }
  auto map = std::make_shared<Map>();
  map->calibration_id = m.calibration_id();
  std::vector<localization::AnchorOffsetLearner::MapAnchor> offsets;
  const std::vector<Eigen::Matrix3d> covariances = anchor_covariances(m);
  for (std::size_t i = 0; i < m.anchors().size(); ++i) {
    const msg::Anchor& a = m.anchors()[i];
    localization::AnchorRange ref;
    ref.anchor_id = a.id();
    ref.anchor_position = dds::to_vector(a.position());
    ref.anchor_covariance = covariances[i];
    ref.range_offset_m = a.range_offset();
    ref.range_offset_variance_m2 = a.range_offset_variance();
    map->anchors[a.id()] = ref;
    offsets.push_back({a.id(), a.range_offset(), a.range_offset_variance()});
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (propagated) {
    // The calibrator publishes the propagated map of calibration k only after map k; one that
    // arrives after map k+1 (the two topics are not ordered) is older than what is in use.
    if (map_ && m.calibration_id() < map_->calibration_id) {
      ++stats_.stale_propagated_maps;
      return;
    }
    set_learner_map(offsets, m.calibration_id());
    map_ = std::move(map);
    if (sharding_) sharding_->ready();
    ++stats_.propagated_maps;
    spdlog::debug("propagated anchor map of calibration {}", m.calibration_id());
    return;
  }
  if (map_ && m.calibration_id() < map_->calibration_id)
    spdlog::warn("anchor map {} is older than map {} in use; using it as the newest received "
                 "(a calibrator restarted without its state file?)",
                 m.calibration_id(), map_->calibration_id);
  set_learner_map(offsets, m.calibration_id());
  map_ = std::move(map);
  if (sharding_) sharding_->ready();
  ++stats_.maps;
  stats_.calibration_id = m.calibration_id();
  spdlog::info("anchor map {} with {} anchors (residual {:.3f} m)", m.calibration_id(), m.anchors().size(),
               m.residual_rms());
}

void LocalizerNode::on_ranges(const msg::RangeArray& r) {
  // One tag update is the ranges of one tag (initiator) in one sample.
  std::map<uint16_t, std::vector<const msg::Range*>> by_tag;
  uint64_t ignored = 0;
  for (const msg::Range& range : r.ranges()) {
    if (range.kind() == msg::Range_Constants::KIND_ANCHOR_TAG) by_tag[range.initiator()].push_back(&range);
    else ++ignored;
  }
  // Sharded: a sample may hold other shards' tags too (or reach us while the writers' filters
  // catch up with a change of the shards alive); those are theirs.
  uint64_t not_served = 0;
  for (auto it = by_tag.begin(); it != by_tag.end();) {
    const builtin_interfaces::msg::Time& t = it->second.front()->stamp();  // as on_tag_update() takes it
    if (serves(it->first, dds::to_seconds(t.sec() != 0 || t.nanosec() != 0 ? t : r.header().stamp()))) {
      ++it;
      continue;
    }
    not_served += 1;
    it = by_tag.erase(it);
  }
  std::shared_ptr<const Map> map;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    map = map_;
    stats_.ignored_ranges += ignored;
    stats_.not_served += not_served;
    stats_.tag_updates += by_tag.size();
    if (!map) {
      stats_.no_map += by_tag.size();
      return;
    }
  }
  std::vector<localization::AnchorRange> input;
  for (const auto& [tag, ranges] : by_tag) {
    const builtin_interfaces::msg::Time stamp =
        ranges.front()->stamp().sec() != 0 || ranges.front()->stamp().nanosec() != 0 ? ranges.front()->stamp()
                                                                                     : r.header().stamp();
    on_tag_update(tag, ranges, stamp, *map, input);
  }
}

// The map's view of the ranges: usable distances, one per anchor, to anchors of the map.
LocalizerNode::RangeCounts LocalizerNode::collect_ranges(const std::vector<const msg::Range*>& ranges, const Map& map,
                                                         std::vector<localization::AnchorRange>& input) const {
  RangeCounts counts;
  input.clear();
  std::vector<uint16_t> seen;  // a handful of anchors: a search beats a tree's allocations
  seen.reserve(ranges.size());
  for (const msg::Range* range : ranges) {
    if (!localization::usable_distance(range->distance(), solver_.options())) {
      ++counts.invalid;
      continue;
    }
    if (std::find(seen.begin(), seen.end(), range->responder()) != seen.end()) {
      ++counts.duplicate;
      continue;
    }
    seen.push_back(range->responder());
    const auto it = map.anchors.find(range->responder());
    if (it == map.anchors.end()) {
      ++counts.unknown;
      continue;
    }
    localization::AnchorRange in = it->second;
    in.distance_m = range->distance();
    in.stddev_m = range->stddev();
    input.push_back(in);
  }
  return counts;
}

namespace {

bool same_ranges(const std::vector<std::pair<uint16_t, float>>& last, const std::vector<const msg::Range*>& ranges) {
  if (last.size() != ranges.size()) return false;
  for (std::size_t i = 0; i < ranges.size(); ++i)
    if (last[i].first != ranges[i]->responder() || last[i].second != ranges[i]->distance()) return false;
  return true;
}

}  // namespace

// Out of order or repeated: an update before the tag's last one, or the same update again. Two
// different updates may share a stamp (a bridge stamps the lines of one read() alike). A last
// stamp far ahead of the clock means the clock was set back: start over. mutex_ held.
bool LocalizerNode::take_stamp(uint16_t tag, double stamp_s, const std::vector<const msg::Range*>& ranges) {
  if (!(stamp_s > 0.0)) return true;
  LastUpdate& last = last_update_[tag];
  const bool older = stamp_s < last.stamp_s;
  const bool repeated = stamp_s == last.stamp_s && same_ranges(last.ranges, ranges);
  if ((older || repeated) && !dds::clock_set_back(last.stamp_s, dds::wall_now_s())) {
    ++stats_.stale_updates;
    return false;
  }
  last.stamp_s = stamp_s;
  last.ranges.clear();  // keeps its capacity: no allocation per update
  for (const msg::Range* range : ranges) last.ranges.emplace_back(range->responder(), range->distance());
  return true;
}

void LocalizerNode::on_tag_update(uint16_t tag, const std::vector<const msg::Range*>& ranges,
                                  const builtin_interfaces::msg::Time& stamp, const Map& map,
                                  std::vector<localization::AnchorRange>& input) {
  const RangeCounts counts = collect_ranges(ranges, map, input);
  const double stamp_s = dds::to_seconds(stamp);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.invalid_ranges += counts.invalid;
    stats_.duplicate_ranges += counts.duplicate;
    if (!take_stamp(tag, stamp_s, ranges)) return;
  }
  localization::Fix fix;
  const bool enough = input.size() >= 3;
  if (enough) fix = solve_with_offset(tag, stamp_s, input);  // input: as solved
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.unknown_anchor_ranges += counts.unknown;
    if (!enough) ++stats_.too_few_anchors;
    else if (!fix.ok) ++stats_.unsolved;
    else if (fix.rejected_anchor_id) ++stats_.outliers_rejected;
  }
  if (!enough) return;
  if (!fix.ok) {
    spdlog::debug("tag {:04x}: no fix: {}", tag, fix.reason);
    return;
  }
  publish_fix(tag, stamp, fix, map.calibration_id);
  learn_from(tag, stamp_s, input, fix);
}

localization::Fix LocalizerNode::solve_with_offset(uint16_t tag, double stamp_s,
                                                 std::vector<localization::AnchorRange>& ranges) {
  if (!(offsets_.options().initial_sigma_m > 0.0)) return solver_.solve(ranges);
  localization::OffsetPrior prior;
  {
    std::lock_guard<std::mutex> lock(offset_mutex_);
    prior = offsets_.prior(tag, stamp_s);
    // The learnt anchor offsets go onto the map's (with their variance) for this solve.
    if (learn_anchor_offsets_) anchor_offsets_.apply(ranges, stamp_s);
  }
  // A tag's first update, or one whose ranges contradict its tracked offset, has the offset
  // found from its own ranges.
  return localization::solve_tracked(solver_, offsets_.options(), ranges, prior);
}

void LocalizerNode::learn_from(uint16_t tag, double stamp_s, const std::vector<localization::AnchorRange>& ranges,
                               const localization::Fix& fix) {
  if (!(offsets_.options().initial_sigma_m > 0.0)) return;
  std::lock_guard<std::mutex> lock(offset_mutex_);
  if (learn_anchor_offsets_ && anchor_offsets_.learn(tag, stamp_s, ranges, fix, solver_.options())) {
    anchor_offset_fixes_ = anchor_offsets_.fixes_learnt();
    log_anchor_offsets(stamp_s);
  }
  if (!offsets_.update(tag, stamp_s, fix, solver_.options().dimensions)) return;
  // Now and then per tag: what the tracker has learnt (the metres this tag's ranges read long).
  double& logged = offset_logged_s_[tag];
  if (stamp_s - logged >= kOffsetLogPeriodS || stamp_s < logged) {
    logged = stamp_s;
    const auto state = offsets_.state(tag);
    spdlog::info("tag {:04x}: range offset {:+.3f} m (sd {:.3f}) from {} updates", tag, state->mean_m,
                 std::sqrt(state->variance_m2), state->updates);
  }
}

void LocalizerNode::publish_fix(uint16_t tag, const builtin_interfaces::msg::Time& stamp,
                                const localization::Fix& fix, uint32_t calibration_id) {
  msg::TagFix out;
  out.header(dds::make_header(network_, stamp));
  out.tag(tag);
  out.position(dds::to_point(fix.position));
  out.covariance(dds::to_row_major(fix.covariance));
  out.calibration_id(calibration_id);
  out.anchors_used(static_cast<uint8_t>(fix.anchors_used));
  out.residual_rms(static_cast<float>(fix.residual_rms));
  fix_writer_.publish(out);

  geometry_msgs::msg::PoseWithCovarianceStamped pose;
  pose.header(out.header());
  pose.pose().pose().position(out.position());
  pose.pose().pose().orientation().w(1.0);
  std::array<double, 36>& cov = pose.pose().covariance();
  cov.fill(0.0);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) cov[static_cast<size_t>(6 * r + c)] = fix.covariance(r, c);
  // Orientation is not measured: marked unknown with -1 on its diagonal (the sensor_msgs convention).
  cov[21] = cov[28] = cov[35] = -1.0;

  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.fixes;
  }
  pose_writers_.publish(tag, pose);
  if (tag_tf_) tag_tf_->on_fix(tag, stamp, fix.position);
}

}  // namespace uwb::localizer_node
