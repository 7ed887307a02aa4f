// The tag's own range offset b (its antenna delay plus what the anchors share beyond their map
// offsets), carried from one update to the next per tag by a scalar Kalman filter, so that an
// update with little redundancy (4 anchors in 2-D) uses what earlier ones learnt. Not thread-safe:
// the owner (the localizer node) serialises calls. Localizer::solve stays pure: the tracker gives
// it the prior and takes back the fix's estimate.
//
// Model: b is a random walk, Var grows by process_sigma^2 per second. Localizer::solve with the
// predicted prior returns the posterior (mean, variance) of b; that becomes the state. The
// posterior variance is floored: an update's offset estimate errs by the per-pair systematic
// errors, which are the same in every update of a tag that stays put, so N updates do not shrink
// that error by sqrt(N) and the filter must not claim they do.
#pragma once

#include <cstdint>
#include <optional>
#include <unordered_map>

#include "uwb/localization/types.hpp"

namespace uwb::localization {

struct TagOffsetOptions {
  // Prior SD of a tag seen for the first time (mean 0). 0.15 m: LIAS DWM1001 tags, uncorrected,
  // carry b = +0.16..+0.20 m (1.2 SD), and 8 anchors estimate b to ~0.05 m, so the data dominate;
  // a 4-anchor 2-D update (1 dof) is still kept from trading b against the position freely.
  double initial_sigma_m = 0.15;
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
  // last update (never beyond the initial prior), or N(0, initial_sigma^2) for a new tag.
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

}  // namespace uwb::localization
