// The tag's own range offset b (its antenna delay plus what the anchors share beyond their map
// offsets), carried from one update to the next per tag by a scalar Kalman filter, so that an
// update with little redundancy (4 anchors in 2-D) uses what earlier ones learnt. Not thread-safe:
// the owner (the localizer node) serialises calls. Localizer::solve stays pure: the tracker gives
// it the prior and takes back the fix's estimate.
//
// Model: b is a random walk, Var grows by process_sigma^2 per second. Localizer::solve with the
// predicted prior returns the posterior (mean, variance) of b; that becomes the state. A tag with
// no state (seen for the first time, or its state grown stale) has its offset from its own update
// (first_sigma_m: free by default), so a tag that reads 0.7 m long is fixed right from the start;
// an update whose ranges contradict the state (solve_tracked) is solved again the same way. The
// posterior variance is floored: an update's offset estimate errs by the per-pair systematic
// errors, which are the same in every update of a tag that stays put, so N updates do not shrink
// that error by sqrt(N) and the filter must not claim they do.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_map>

#include "uwb/localization/localizer.hpp"
#include "uwb/localization/types.hpp"

namespace uwb::localization {

struct TagOffsetOptions {
  // The spread of the tags' offsets about 0, and the largest SD a tracked state may grow to: a
  // state that grows beyond it is stale and the tag starts over (first_sigma_m). 0.15 m: LIAS
  // DWM1001 tags, uncorrected, carry b = +0.16..+0.20 m (1.2 SD).
  double initial_sigma_m = 0.15;
  // Prior SD (mean 0) of a tag with no state; +inf (kFreeOffset's SD): none, b is found from the
  // update's own ranges (dimensions + 1 of them determine it; one more tests for an outlier, two
  // more name it). A finite value (e.g. initial_sigma_m, the localizer's earlier rule) keeps a 4-anchor
  // 2-D update from trading b against the position, but throws the ranges of a tag far outside
  // it out as NLOS until the state catches up.
  double first_sigma_m = std::numeric_limits<double>::infinity();
  // Random walk of b, m per sqrt(s). On the static LIAS run 10-s means of b drift < 2 mm in 100 s
  // (~0.0002 m/sqrt(s)); 0.003 leaves room for a moving tag's orientation and body effects
  // (1 cm in 10 s) while a few seconds without ranges barely loosen the estimate.
  double process_sigma_m_per_sqrt_s = 0.003;
  // Floor of the posterior SD: per-pair errors (~0.07 m, range_model.systematic_sigma_m) enter
  // an 8-anchor estimate of b as ~0.07 / sqrt(8) = 0.025 m and do not average over updates.
  double floor_sigma_m = 0.03;
};

// nullptr when usable, else a static one-line reason.
const char* validate_tag_offset_options(const TagOffsetOptions& options) noexcept;

class TagOffsetTracker {
 public:
  struct State {
    double mean_m = 0.0;
    double variance_m2 = 0.0;
    double stamp_s = 0.0;       // of the last update learnt from
    std::uint64_t updates = 0;  // fixes learnt from
  };

  explicit TagOffsetTracker(const TagOffsetOptions& options = TagOffsetOptions{});

  const TagOffsetOptions& options() const noexcept { return options_; }

  // The prior for an update of `tag` at stamp_s: the state grown by the random walk since its
  // last update, or N(0, first_sigma^2) for a tag with no state or a state grown beyond
  // initial_sigma_m (stale).
  OffsetPrior prior(std::uint16_t tag, double stamp_s) const noexcept;

  // Learns from a fix solved with prior(tag, stamp_s). Returns false (state unchanged) when the
  // fix says nothing about b beyond its prior: no fix, fewer than dimensions + 2 ranges used, or
  // an ambiguous fix (several solutions, b not one Gaussian).
  bool update(std::uint16_t tag, double stamp_s, const Fix& fix, int dimensions);

  std::optional<State> state(std::uint16_t tag) const;

 private:
  TagOffsetOptions options_;
  std::unordered_map<std::uint16_t, State> states_;
};

// The prior of a tag with no state (see TagOffsetOptions::first_sigma_m).
OffsetPrior first_prior(const TagOffsetOptions& options) noexcept;

// Localizer::solve with `prior` (from TagOffsetTracker::prior with these options); the fix to
// publish and to pass to TagOffsetTracker::update. When that fix left a range out or failed the
// chi-square test and the offset the update's ranges give alone is more than 3 sigma from the
// prior's (the tag's offset moved: another map's anchor offsets, a restarted device, a first
// prior too narrow), the fix with the offset free is returned instead. A free offset that the
// ranges cannot determine (no fix: e.g. 3-D over anchors nearly in one plane, no height prior)
// falls back to the spread N(0, initial_sigma_m^2).
Fix solve_tracked(const Localizer& localizer, const TagOffsetOptions& options, const AnchorRange* ranges,
                  std::size_t count, const OffsetPrior& prior) noexcept;
template <class Container>
Fix solve_tracked(const Localizer& localizer, const TagOffsetOptions& options, const Container& ranges,
                  const OffsetPrior& prior) noexcept {
  return solve_tracked(localizer, options, ranges.data(), ranges.size(), prior);
}

}  // namespace uwb::localization
