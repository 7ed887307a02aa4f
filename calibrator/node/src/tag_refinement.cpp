#include "uwb/calibrator_node/tag_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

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

TagRefinement::TagRefinement(const config::Deployment& d)
    : period_s_(d.calibrator.refine_period_s), refiner_(refiner_options(d)) {
  for (const config::AnchorConfig& a : d.anchors)
    if (!a.odometry_topic.empty()) carried_.push_back(a.id);
}

// Anchors the new map puts beyond 3 sigma (of both maps together) from where the last one had
// them: a robot moved them, and tags must not pull them back.
std::vector<uint16_t> TagRefinement::moved_since(const std::vector<calibration::AnchorEstimate>& map) const {
  std::vector<uint16_t> moved = carried_;
  for (const auto& a : map)
    for (const auto& b : last_reset_)
      if (a.id == b.id) {
        const double var = (a.covariance + b.covariance).trace() + 1e-6;
        if ((a.position - b.position).squaredNorm() > 9.0 * var) moved.push_back(a.id);
      }
  return moved;
}

void TagRefinement::on_map(const std::vector<calibration::AnchorEstimate>& map, const Eigen::MatrixXd* joint) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool usable_joint = joint && joint->rows() == static_cast<Eigen::Index>(4 * map.size());
  refiner_.reset(map, std::numeric_limits<double>::quiet_NaN(), usable_joint ? joint : nullptr, moved_since(map));
  last_reset_ = map;
}

bool TagRefinement::on_tag_update(const calibration::TagUpdate& update) {
  if (!enabled()) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!refiner_.has_map()) return false;
  ++stats_.tag_updates;
  if (refiner_.add(update)) ++stats_.counted;
  latest_stamp_s_ = std::max(latest_stamp_s_, update.stamp_s);
  if (last_refine_s_ == 0.0) last_refine_s_ = update.stamp_s;
  return latest_stamp_s_ - last_refine_s_ >= period_s_;
}

std::string TagRefinement::describe(const calibration::Refinement& r,
                                    const std::vector<calibration::AnchorEstimate>& before) {
  double moved = 0.0, offset = 0.0;
  for (std::size_t i = 0; i < r.anchors.size() && i < before.size(); ++i) {
    moved = std::max(moved, (r.anchors[i].position - before[i].position).norm());
    offset = std::max(offset, std::fabs(r.anchors[i].range_offset - before[i].range_offset));
  }
  return fmt::format("refined from {} tag updates ({} ranges discounted, residual {:.3f} m): anchors moved up to "
                     "{:.3f} m, range offsets up to {:.3f} m",
                     r.updates, r.discounted, r.residual_rms_m, moved, offset);
}

std::optional<std::vector<calibration::AnchorEstimate>> TagRefinement::refine(
    const std::vector<calibration::AnchorEstimate>& published, std::string& note) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!refiner_.has_map() || latest_stamp_s_ - last_refine_s_ < period_s_) return std::nullopt;
  last_refine_s_ = latest_stamp_s_;
  if (refiner_.pending_updates() < refiner_.options().min_updates) return std::nullopt;
  const calibration::Refinement r = refiner_.refine(latest_stamp_s_);
  if (!r.ok) {
    ++stats_.failed;
    note = stats_.last = "refinement from tags failed: " + r.reason;
    return std::nullopt;
  }
  ++stats_.refinements;
  note = stats_.last = describe(r, published);
  if (!refiner_.moved_beyond_sigma(published)) return std::nullopt;
  ++stats_.refined_maps;
  return r.anchors;
}

namespace {

bool discounted(const calibration::PairRange& p, const calibration::Result& round) {
  for (const calibration::DiscountedPair& d : round.discounted)
    if ((d.from == p.from && d.to == p.to) || (d.from == p.to && d.to == p.from)) return true;
  return false;
}

}  // namespace

std::optional<std::vector<calibration::AnchorEstimate>> TagRefinement::fuse_round(
    const std::vector<calibration::PairRange>& pairs, const calibration::Result& round, std::string& note) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!refiner_.has_map()) return std::nullopt;
  std::vector<calibration::PairRange> kept;
  for (const calibration::PairRange& p : pairs)
    if (!discounted(p, round)) kept.push_back(p);
  refiner_.add_pairs(kept);
  const calibration::Refinement r = refiner_.refine(latest_stamp_s_ > 0.0 ? latest_stamp_s_ : last_refine_s_);
  if (!r.ok) {
    note = "the round could not be fused with the surveyed map (" + r.reason + "): its own map is published";
    return std::nullopt;
  }
  note = fmt::format("the round fused with the surveyed map ({} pairs, residual {:.3f} m)", r.pairs, r.residual_rms_m);
  last_reset_ = r.anchors;
  return r.anchors;
}

std::vector<calibration::CarriedOffset> TagRefinement::carried_offsets() const {
  if (!enabled()) return {};
  std::lock_guard<std::mutex> lock(mutex_);
  return refiner_.carried_offsets();
}

RefinementStats TagRefinement::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace uwb::calibrator_node
