#include "uwb/calibration/map_trial.hpp"

#include <algorithm>
#include <cmath>

#include <cstdio>

namespace uwb::calibration {
namespace {

// The trial's solver: the refiner's tag model, no outlier search (both maps see the same ranges,
// and a range left out on one map only would make the two sums incomparable).
localization::Options trial_options(localization::Options o) {
  o.reject_outliers = false;
  o.refuse_ambiguous = false;
  return o;
}

// A range residual counts at most this much (metres): an NLOS range must not decide the trial.
constexpr double kResidualCapM = 0.3;

}  // namespace

// Unlike the localizer's, a refiner's fix refuses to be ambiguous (learning from a mirror image
// would teach the map the wrong geometry) and tests outliers at 0.1 % (a misplaced anchor makes
// good ranges misfit; the adjustment's robust loss handles what the test lets through). Like the
// localizer's, only a long range is left out: NLOS only lengthens a range, while a range that
// reads short is evidence that an anchor is misplaced, which is what the refiner is there to find.
localization::Options tag_fix_options(const RefinerOptions& o) {
  localization::Options l;
  l.outliers_long_only = true;
  l.dimensions = o.tag_dimensions;
  l.tag_height = o.tag_height_m;
  l.height_prior_sigma_m = o.tag_dimensions == 3 ? o.tag_height_sigma_m : 0.0;
  l.systematic_sigma_m = o.systematic_sigma_m;
  l.default_range_stddev_m = o.default_stddev_m;
  return l;
}

MapTrial::MapTrial(const localization::Options& fix_options, const TrialOptions& options)
    : localizer_(trial_options(fix_options)), options_(options) {}

void MapTrial::propose(const std::vector<AnchorEstimate>& candidate, const std::vector<AnchorEstimate>& in_use) {
  candidate_ = candidate;
  in_use_ = in_use;
  seen_ = 0;
  candidate_sum_ = in_use_sum_ = 0.0;
  reason_.clear();
  verdict_ = Verdict::kPending;
  if (candidate.size() != in_use.size()) return;  // a new anchor set: only the tags can judge it
  for (std::size_t i = 0; i < candidate.size(); ++i) {
    const Eigen::Vector3d step = candidate[i].position - in_use[i].position;
    const double variance = (candidate[i].covariance + in_use[i].covariance).trace();
    if (step.squaredNorm() > options_.step_sigmas * options_.step_sigmas * std::max(variance, 1e-8)) {
      verdict_ = Verdict::kFailed;
      char line[160];
      std::snprintf(line, sizeof line, "anchor %u would move %.3f m, beyond %.0f SD (%.3f m) of the two maps",
                    candidate[i].id, step.norm(), options_.step_sigmas, std::sqrt(variance));
      reason_ = line;
      return;
    }
  }
}

MapTrial::Verdict MapTrial::add(const TagUpdate& update) {
  if (verdict_ != Verdict::kPending) return Verdict::kNone;
  double on_candidate = 0.0, on_in_use = 0.0;
  if (!fit(candidate_, update, on_candidate) || !fit(in_use_, update, on_in_use)) return verdict_;
  candidate_sum_ += on_candidate;
  in_use_sum_ += on_in_use;
  if (++seen_ >= options_.updates) decide();
  return verdict_;
}

void MapTrial::decide() {
  const double n = static_cast<double>(seen_);
  const double candidate_rms = std::sqrt(candidate_sum_ / n), in_use_rms = std::sqrt(in_use_sum_ / n);
  const bool passed = candidate_sum_ <= (1.0 + options_.tolerance) * in_use_sum_;
  verdict_ = passed ? Verdict::kPassed : Verdict::kFailed;
  char line[160];
  std::snprintf(line, sizeof line, "%zu updates it was not fitted to: range residual %.4f m on it, %.4f m on the map in use",
                seen_, candidate_rms, in_use_rms);
  reason_ = line;
}

// The update's mean squared range residual (capped) on `map`, its tag offset free.
bool MapTrial::fit(const std::vector<AnchorEstimate>& map, const TagUpdate& update, double& squared_residual) const {
  std::vector<localization::AnchorRange> in;
  for (const TagRange& r : update.ranges) {
    const auto a = std::find_if(map.begin(), map.end(), [&](const AnchorEstimate& e) { return e.id == r.anchor; });
    if (a == map.end() || !localization::usable_distance(r.distance_m, localizer_.options())) continue;
    localization::AnchorRange x;
    x.anchor_id = r.anchor;
    x.anchor_position = a->position;
    x.distance_m = r.distance_m;
    x.stddev_m = r.stddev_m;
    x.range_offset_m = a->range_offset;
    in.push_back(x);
  }
  if (static_cast<int>(in.size()) < localizer_.options().dimensions + 2) return false;
  const localization::Fix fix = localizer_.solve(in, localization::OffsetPrior{0.0, localization::kFreeOffset});
  if (!fix.ok) return false;
  double sum = 0.0;
  for (const localization::AnchorRange& x : in) {
    const double r = x.distance_m - x.range_offset_m - fix.offset_m - (fix.position - x.anchor_position).norm();
    sum += std::min(r * r, kResidualCapM * kResidualCapM);
  }
  squared_residual = sum / static_cast<double>(in.size());
  return true;
}

}  // namespace uwb::calibration
