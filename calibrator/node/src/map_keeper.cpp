#include "uwb/calibrator_node/map_keeper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "uwb/calibrator_node/node_options.hpp"

namespace uwb::calibrator_node {

calibration::RefinerOptions refiner_options(const config::Deployment& d) {
  calibration::RefinerOptions o;
  o.dimensions = d.calibrator.dimensions;
  o.tag_dimensions = d.localizer.dimensions;
  o.tag_height_m = d.localizer.tag_height;
  o.tag_height_sigma_m = d.localizer.height_prior_sigma_m;
  o.systematic_sigma_m = d.range_model.systematic_sigma_m;
  if (d.range_model.offset_sigma_m > 0.0) o.unknown_offset_sigma_m = d.range_model.offset_sigma_m;
  return o;
}

std::optional<std::vector<calibration::AnchorEstimate>> survey_map(const config::Deployment& d) {
  std::vector<calibration::AnchorEstimate> map;
  for (const config::AnchorConfig& a : d.anchors) {
    if (!a.position) return std::nullopt;
    calibration::AnchorEstimate e;
    e.id = a.id;
    e.position = *a.position;
    e.is_fixed = a.fixed;
    if (!a.fixed) e.covariance = a.position_sigma_m * a.position_sigma_m * Eigen::Matrix3d::Identity();
    map.push_back(e);
  }
  return map;
}

namespace {

bool surveyed_without_fixed(const config::Deployment& d) {
  return survey_map(d).has_value() &&
         std::none_of(d.anchors.begin(), d.anchors.end(), [](const config::AnchorConfig& a) { return a.fixed; });
}

bool same_anchors(const std::vector<calibration::AnchorSpec>& specs, const StoredMap& map) {
  if (specs.size() != map.anchors.size()) return false;
  for (std::size_t i = 0; i < specs.size(); ++i)
    if (specs[i].id != map.anchors[i].id) return false;
  return true;
}

// The pairs a round's solve kept (those it discounted as NLOS stay out of the fusion too).
std::vector<calibration::PairRange> kept_pairs(const std::vector<calibration::PairRange>& pairs,
                                               const calibration::Result& round) {
  std::vector<calibration::PairRange> kept;
  for (const calibration::PairRange& p : pairs) {
    const bool discounted = std::any_of(round.discounted.begin(), round.discounted.end(), [&](const auto& d) {
      return (d.from == p.from && d.to == p.to) || (d.from == p.to && d.to == p.from);
    });
    if (!discounted) kept.push_back(p);
  }
  return kept;
}

std::string describe(const calibration::Refinement& r, const std::vector<calibration::AnchorEstimate>& before) {
  double moved = 0.0, offset = 0.0;
  for (std::size_t i = 0; i < r.anchors.size() && i < before.size(); ++i) {
    moved = std::max(moved, (r.anchors[i].position - before[i].position).norm());
    offset = std::max(offset, std::fabs(r.anchors[i].range_offset - before[i].range_offset));
  }
  return fmt::format("refined from {} tag updates ({} ranges discounted, residual {:.3f} m): anchors moved up to "
                     "{:.3f} m, range offsets up to {:.3f} m",
                     r.updates, r.discounted, r.residual_rms_m, moved, offset);
}

}  // namespace

MapKeeper::MapKeeper(const config::Deployment& d)
    : period_s_(d.calibrator.refine_period_s),
      surveyed_frame_(surveyed_without_fixed(d)),
      specs_(anchor_specs(d)),
      survey_(survey_map(d)),
      refiner_(refiner_options(d)),
      trial_(calibration::tag_fix_options(refiner_options(d))) {
  for (const config::AnchorConfig& a : d.anchors)
    if (!a.odometry_topic.empty()) on_robots_.push_back(a.id);
}

std::optional<StoredMap> MapKeeper::start(std::optional<StoredMap> restored, double wall_s, std::string& note) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (restored) last_id_ = restored->calibration_id;
  if (restored && same_anchors(specs_, *restored)) {
    current_ = restored;
    reset_belief(*restored);
    note = "restored";
    return current_;
  }
  if (restored) note = fmt::format("its anchors are not this deployment's (calibration ids continue from {})", last_id_);
  if (!survey_) return std::nullopt;
  const StoredMap map = publish(*survey_, {}, 0, 0.0, wall_s);
  reset_belief(map);
  return map;
}

std::optional<StoredMap> MapKeeper::current() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return current_;
}

uint32_t MapKeeper::last_id() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_id_;
}

KeeperStats MapKeeper::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

// With a belief, its offsets at the round's stamp (its random walk run that far, once; the carry's
// floor still applies: a round must not take a device's offset as better known than 2 cm);
// without one (refinement off), the map's offsets carried over the time since it was made.
RoundPrior MapKeeper::round_prior(double round_stamp_s, double wall_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  RoundPrior prior;
  if (!current_) return prior;
  for (const auto& a : current_->anchors) prior.positions.push_back({a.id, a.position});
  if (refines() && refiner_.has_map()) {
    prior.offsets = calibration::carry_offsets(refiner_.carried_offsets_at(round_stamp_s), 0.0);
  } else {
    prior.offsets = calibration::carry_offsets(current_->anchors, std::max(0.0, wall_s - current_->stamp_s));
  }
  return prior;
}

std::optional<StoredMap> MapKeeper::accept_round(const std::vector<calibration::PairRange>& pairs,
                                                 const calibration::Result& result, uint32_t request_id,
                                                 double round_stamp_s, double wall_s, std::string& note) {
  std::lock_guard<std::mutex> lock(mutex_);
  trial_.clear();  // a round's map supersedes a candidate on trial
  if (!surveyed_frame_ || !refiner_.has_map()) {
    const StoredMap map = publish(result.anchors, result.joint_covariance, request_id, result.residual_rms_m, wall_s);
    reset_belief(map);
    return map;
  }
  // In the survey's frame the round's own map is in the gauge's: its ranges are fused with the
  // belief instead, and the map keeps the survey's frame.
  refiner_.add_pairs(kept_pairs(pairs, result));
  const calibration::Refinement r = refiner_.refine(std::max(round_stamp_s, latest_stamp_s_));
  if (!r.ok) {
    note = "the round could not be fused with the surveyed map (" + r.reason + "): the map is kept as it was";
    return std::nullopt;
  }
  note = fmt::format("the round fused with the surveyed map ({} pairs, residual {:.3f} m)", r.pairs, r.residual_rms_m);
  return publish(r.anchors, refiner_.joint_covariance(), request_id, result.residual_rms_m, wall_s);
}

std::optional<StoredMap> MapKeeper::on_tag_update(const calibration::TagUpdate& update, double wall_s,
                                                  std::string& note) {
  if (!refines()) return std::nullopt;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!refiner_.has_map()) return std::nullopt;
  ++stats_.tag_updates;
  if (refiner_.add(update)) ++stats_.counted;
  latest_stamp_s_ = std::max(latest_stamp_s_, update.stamp_s);
  if (!refine_clock_started_) {
    refine_clock_started_ = true;
    last_refine_s_ = update.stamp_s;
  }
  // The update judges the candidate on trial before it can start a new one: it was not fitted to it.
  const calibration::MapTrial::Verdict verdict = trial_.add(update);
  if (verdict == calibration::MapTrial::Verdict::kPassed || verdict == calibration::MapTrial::Verdict::kFailed)
    return end_trial(verdict, wall_s, note);
  if (latest_stamp_s_ - last_refine_s_ >= period_s_) refine(note);
  return std::nullopt;
}

void MapKeeper::refine(std::string& note) {
  last_refine_s_ = latest_stamp_s_;
  if (refiner_.pending_updates() < refiner_.options().min_updates) return;
  const calibration::Refinement r = refiner_.refine(latest_stamp_s_);
  if (!r.ok) {
    ++stats_.failed;
    note = stats_.last = "refinement from tags failed: " + r.reason;
    return;
  }
  ++stats_.refinements;
  note = stats_.last = describe(r, current_->anchors);
  if (!refiner_.moved_beyond_sigma(current_->anchors)) return;
  ++stats_.candidates;
  trial_.propose(r.anchors, current_->anchors);
  if (trial_.verdict() == calibration::MapTrial::Verdict::kFailed) {
    ++stats_.held_back;
    note = stats_.last = "refined map held back: " + trial_.reason();
  }
}

std::optional<StoredMap> MapKeeper::end_trial(calibration::MapTrial::Verdict verdict, double wall_s,
                                              std::string& note) {
  if (verdict == calibration::MapTrial::Verdict::kFailed) {
    ++stats_.held_back;
    note = stats_.last = "refined map held back: " + trial_.reason();
    return std::nullopt;
  }
  ++stats_.refined_maps;
  note = stats_.last = "refined map passed its trial: " + trial_.reason();
  // The belief is the candidate's (nothing refined it since): its covariance goes out with it.
  return publish(trial_.candidate(), refiner_.joint_covariance(), 0, current_ ? current_->residual_rms : 0.0, wall_s);
}

StoredMap MapKeeper::publish(std::vector<calibration::AnchorEstimate> anchors, Eigen::MatrixXd joint,
                             uint32_t request_id, double residual_rms, double wall_s) {
  StoredMap map;
  map.calibration_id = ++last_id_;
  map.request_id = request_id;
  map.residual_rms = residual_rms;
  map.stamp_s = wall_s;
  map.anchors = std::move(anchors);
  map.joint = std::move(joint);
  current_ = map;
  return map;
}

// Anchors the new map puts beyond 3 sigma (of both maps together) from where the belief had them:
// a robot moved them, and tags must not pull them back.
std::vector<uint16_t> MapKeeper::moved_since(const std::vector<calibration::AnchorEstimate>& map) const {
  std::vector<uint16_t> moved = on_robots_;
  const std::vector<calibration::AnchorEstimate> belief = refiner_.map();  // once: it is computed
  for (const auto& a : map)
    for (const auto& b : belief)
      if (a.id == b.id) {
        const double var = (a.covariance + b.covariance).trace() + 1e-6;
        if ((a.position - b.position).squaredNorm() > 9.0 * var) moved.push_back(a.id);
      }
  return moved;
}

void MapKeeper::reset_belief(const StoredMap& map) {
  const bool usable_joint = map.joint.rows() == static_cast<Eigen::Index>(4 * map.anchors.size());
  refiner_.reset(map.anchors, std::numeric_limits<double>::quiet_NaN(), usable_joint ? &map.joint : nullptr,
                 moved_since(map.anchors));
}

}  // namespace uwb::calibrator_node
