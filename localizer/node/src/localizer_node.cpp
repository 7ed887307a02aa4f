#include "uwb/localizer_node/localizer_node.hpp"
#include "uwb/localizer_node/localizer_health.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "uwb/dds/convert.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/tag_shard_filter.hpp"
#include "uwb/dds/tag_updates.hpp"
#include "uwb/dds/topics.hpp"

namespace uwb::localizer_node {

namespace msg = uwb_msgs::msg;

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

localization::TagPipelineOptions pipeline_options(const config::Deployment& deployment) {
  localization::TagPipelineOptions o;
  o.solver = solver_options(deployment);
  o.tag_offsets = tag_offset_options(deployment);
  o.learn_anchor_offsets = deployment.range_model.offset_sigma_m > 0.0;
  if (o.learn_anchor_offsets) o.anchor_offsets = anchor_offset_options(deployment);
  o.clock_set_back_s = dds::kClockSetBackS;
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

localization::AnchorMap to_map(const msg::AnchorMap& m) {
  localization::AnchorMap map;
  map.calibration_id = m.calibration_id();
  map.anchors.reserve(m.anchors().size());
  for (const msg::Anchor& a : m.anchors())
    map.anchors.push_back({a.id(), dds::to_vector(a.position()), dds::from_row_major(a.covariance()), a.is_fixed(),
                           a.range_offset(), a.range_offset_variance()});
  return map;
}

void log_map(const msg::AnchorMap& m, bool propagated, const localization::MapOutcome& out) {
  using Kind = localization::MapOutcome::Kind;
  if (out.kind == Kind::kRefused) {
    spdlog::warn("anchor map {} refused: {}; keeping the map in use", m.calibration_id(), out.problem);
    return;
  }
  if (out.read_as_shape)
    spdlog::info("anchor map {} is in the calibration's gauge: its covariances are read as the map's shape "
                 "(largest anchor SD {:.3f} m -> {:.3f} m)",
                 m.calibration_id(), out.largest_sd_before_m, out.largest_sd_after_m);
  if (out.kind == Kind::kStale) return;
  if (out.older_than)
    spdlog::warn("anchor map {} is older than map {} in use; using it as the newest received "
                 "(a calibrator restarted without its state file?)",
                 m.calibration_id(), *out.older_than);
  if (out.learnt_dropped)
    spdlog::info("anchor map {}: its anchors changed; the anchor offsets learnt from {} fixes are dropped",
                 m.calibration_id(), *out.learnt_dropped);
  if (propagated) spdlog::debug("propagated anchor map of calibration {}", m.calibration_id());
  else
    spdlog::info("anchor map {} with {} anchors (residual {:.3f} m)", m.calibration_id(), m.anchors().size(),
                 m.residual_rms());
}

}  // namespace

LocalizerNode::LocalizerNode(dds::Participant& participant, const config::Deployment& deployment, int shard)
    : participant_(participant),
      network_(deployment.network),
      shard_(shard),
      shards_(deployment.localizer.shards),
      shards_alive_(dds::all_shards(deployment.localizer.shards)),
      handover_(shard, deployment.localizer.shards),
      pipeline_(pipeline_options(deployment)),
      fix_writer_(participant, dds::kTags),
      pose_writers_(participant),
      tag_tf_(deployment.tf.tags ? std::make_unique<TagTf>(participant, deployment) : nullptr),
      map_reader_(participant, dds::kAnchors, [this](const msg::AnchorMap& m) { on_map(m, false); }),
      // On the receive thread: a fix is a few microseconds of CPU and non-blocking writes, and the
      // hand-off to a worker would cost more than the fix.
      range_reader_(participant, dds::kRanges, [this](const msg::RangeArray& r) { on_ranges(r); },
                    dds::Delivery::InListener, shard_filter(shard, deployment.localizer.shards)) {
  if (deployment.localizer.use_propagated_map)
    propagated_reader_ = std::make_unique<dds::Reader<msg::AnchorMapPubSubType>>(
        participant, dds::kAnchorsPropagated, [this](const msg::AnchorMap& m) { on_map(m, true); });
  if (shards_ > 1) {
    auto sharding = std::make_unique<ShardServing>(participant, network_, shard_, shards_, kShardGrace, handover_,
                                                   [this](dds::ShardMask alive) { on_shards_alive(alive); });
    std::lock_guard<std::mutex> lock(mutex_);  // on_map() reads sharding_ under it
    sharding_ = std::move(sharding);
    if (pipeline_.has_map()) sharding_->ready();  // the map came first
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
    f.has_map = pipeline_.has_map();
    f.tags = pipeline_.tags_seen();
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
  Stats s;
  static_cast<localization::TagPipelineStats&>(s) = pipeline_.stats();
  s.ignored_ranges = ignored_ranges_;
  s.not_served = not_served_;
  return s;
}

void LocalizerNode::on_map(const msg::AnchorMap& m, bool propagated) {
  // Checked and read before the lock: the range reader's updates wait only for the swap.
  localization::PreparedMap map = localization::TagPipeline::prepare_map(to_map(m));
  localization::MapOutcome out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    out = pipeline_.take_map(std::move(map), propagated);
    if (out.kind == localization::MapOutcome::Kind::kTaken && sharding_) sharding_->ready();
  }
  log_map(m, propagated, out);
}

// On the range reader's thread (its one listener): updates_, stamps_ and result_ are its own.
void LocalizerNode::on_ranges(const msg::RangeArray& r) {
  const std::size_t ignored = dds::group_tag_updates(r, updates_, &stamps_);
  const double now_s = dds::wall_now_s();
  uint64_t not_served = 0;
  for (std::size_t i = 0; i < updates_.size(); ++i) {
    // Sharded: a sample may hold other shards' tags too (or reach us while the writers' filters
    // catch up with a change of the shards alive); those are theirs.
    if (!serves(updates_[i].tag, updates_[i].stamp_s)) {
      ++not_served;
      continue;
    }
    on_tag_update(updates_[i], stamps_[i], now_s);
  }
  if (ignored == 0 && not_served == 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  ignored_ranges_ += ignored;
  not_served_ += not_served;
}

void LocalizerNode::on_tag_update(const localization::TagUpdate& update, const builtin_interfaces::msg::Time& stamp,
                                  double now_s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pipeline_.update(update, now_s, result_);
  }
  if (result_.outcome == localization::UpdateResult::Outcome::kUnsolved)
    spdlog::debug("tag {:04x}: no fix: {}", update.tag, result_.fix.reason);
  if (result_.outcome != localization::UpdateResult::Outcome::kFixed) return;
  publish_fix(update.tag, stamp, result_.fix, result_.calibration_id);
  // Learning does not change the fix: after its TagFix is written.
  localization::LearnOutcome learnt;
  std::vector<std::pair<uint16_t, localization::AnchorOffsetLearner::Estimate>> anchors;
  uint64_t anchor_fixes = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    learnt = pipeline_.learn_from(update, result_);
    if (learnt.anchor_offsets_report_due) {
      anchors = pipeline_.anchor_offset_report(update.stamp_s);
      anchor_fixes = pipeline_.stats().anchor_offset_fixes;
    }
  }
  if (learnt.anchor_offsets_report_due) {
    std::string line;
    for (const auto& [id, e] : anchors)
      line += fmt::format(" {}: {:+.3f} (sd {:.3f})", id, e.offset_m, std::sqrt(e.variance_m2));
    spdlog::info("learnt anchor range offsets from {} fixes, m:{}", anchor_fixes, line);
  }
  // Now and then per tag: what the tracker has learnt (the metres this tag's ranges read long).
  if (const auto& state = learnt.tag_offset_report)
    spdlog::info("tag {:04x}: range offset {:+.3f} m (sd {:.3f}) from {} updates", update.tag, state->mean_m,
                 std::sqrt(state->variance_m2), state->updates);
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

  pose_writers_.publish(tag, pose);
  if (tag_tf_) tag_tf_->on_fix(tag, stamp, fix.position);
}

}  // namespace uwb::localizer_node
