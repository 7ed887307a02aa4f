#include "uwb/localization/tag_offset_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace uwb::localization {

const char* validate_tag_offset_options(const TagOffsetOptions& o) noexcept {
  if (!(std::isfinite(o.initial_sigma_m) && o.initial_sigma_m > 0.0)) {
    return "initial_sigma_m must be finite and > 0";
  }
  if (!(std::isfinite(o.process_sigma_m_per_sqrt_s) && o.process_sigma_m_per_sqrt_s >= 0.0)) {
    return "process_sigma_m_per_sqrt_s must be finite and >= 0";
  }
  if (!(o.first_sigma_m > 0.0)) return "first_sigma_m must be > 0 (+inf: free)";  // NaN too
  if (!(std::isfinite(o.floor_sigma_m) && o.floor_sigma_m >= 0.0 &&
        o.floor_sigma_m <= o.initial_sigma_m)) {
    return "floor_sigma_m must be finite, >= 0 and <= initial_sigma_m";
  }
  return nullptr;
}

TagOffsetTracker::TagOffsetTracker(const TagOffsetOptions& options) : options_(options) {}

OffsetPrior first_prior(const TagOffsetOptions& options) noexcept {
  OffsetPrior p;
  p.variance_m2 = std::isinf(options.first_sigma_m) ? kFreeOffset : options.first_sigma_m * options.first_sigma_m;
  return p;
}

OffsetPrior TagOffsetTracker::prior(std::uint16_t tag, double stamp_s) const noexcept {
  const auto it = states_.find(tag);
  if (it == states_.end()) return first_prior(options_);
  // Prediction of the random walk; an update stamped before the last one (clock stepped back,
  // reordering) adds nothing rather than a negative variance.
  const double elapsed = std::isfinite(stamp_s) ? std::max(0.0, stamp_s - it->second.stamp_s) : 0.0;
  const double q = options_.process_sigma_m_per_sqrt_s;
  OffsetPrior p;
  p.mean_m = it->second.mean_m;
  p.variance_m2 = it->second.variance_m2 + q * q * elapsed;
  if (p.variance_m2 > options_.initial_sigma_m * options_.initial_sigma_m) return first_prior(options_);  // stale
  return p;
}

bool TagOffsetTracker::update(std::uint16_t tag, double stamp_s, const Fix& fix, int dimensions) {
  if (!fix.ok || fix.ambiguous || fix.anchors_used < dimensions + 2) return false;
  if (!(std::isfinite(fix.offset_m) && std::isfinite(fix.offset_variance_m2) &&
        fix.offset_variance_m2 > 0.0)) {
    return false;  // solved without an offset prior: nothing was estimated
  }
  State& s = states_[tag];
  // The fix already fused the prior with this update's ranges: its marginal is the posterior.
  s.mean_m = fix.offset_m;
  s.variance_m2 = std::max(fix.offset_variance_m2, options_.floor_sigma_m * options_.floor_sigma_m);
  if (std::isfinite(stamp_s)) s.stamp_s = std::max(s.stamp_s, stamp_s);
  ++s.updates;
  return true;
}

namespace {

// The update's ranges put the offset more than 3 sigma from `prior` (the free fix's estimate and
// the prior's variance both count).
bool contradicts(const OffsetPrior& prior, const Fix& free) noexcept {
  const double miss = free.offset_m - prior.mean_m;
  return free.ok && miss * miss > 9.0 * (free.offset_variance_m2 + prior.variance_m2);
}

}  // namespace

Fix solve_tracked(const Localizer& localizer, const TagOffsetOptions& options, const AnchorRange* ranges,
                  std::size_t count, const OffsetPrior& prior) noexcept {
  const Fix fix = localizer.solve(ranges, count, prior);
  if (std::isinf(prior.variance_m2)) {
    if (fix.ok) return fix;
    const Fix spread = localizer.solve(ranges, count, OffsetPrior{0.0, options.initial_sigma_m * options.initial_sigma_m});
    return spread.ok ? spread : fix;
  }
  const bool misfit = !fix.ok || fix.rejected_count > 0 || !fix.consistent;
  if (prior.variance_m2 == 0.0 || !misfit) return fix;  // (variance 0: a known offset, not tracked)
  const Fix free = localizer.solve(ranges, count, OffsetPrior{0.0, kFreeOffset});
  return contradicts(prior, free) ? free : fix;
}

std::optional<TagOffsetTracker::State> TagOffsetTracker::state(std::uint16_t tag) const {
  const auto it = states_.find(tag);
  if (it == states_.end()) return std::nullopt;
  return it->second;
}

}  // namespace uwb::localization
