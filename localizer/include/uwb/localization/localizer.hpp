// Multilateration of one tag against a map of anchors: closed-form weighted linear fix, then
// Gauss-Newton refinement, covariance, chi-square outlier rejection and mirror-ambiguity check.
// Allocation-free; safe to call concurrently from several threads on one Localizer.
#pragma once

#include <array>
#include <cstddef>

#include "uwb/localization/types.hpp"

namespace uwb::localization {

// nullptr when the options are usable, else a static one-line reason.
const char* validate_options(const Options& options) noexcept;

class Localizer {
 public:
  // Invalid options do not throw: every solve then returns FixStatus::kInvalidOptions with the
  // reason from validate_options().
  explicit Localizer(const Options& options = Options{});

  const Options& options() const noexcept { return options_; }

  // Without an offset prior: the tag's own range offset is taken as 0.
  Fix solve(const AnchorRange* ranges, std::size_t count) const noexcept;
  // With the tag's range offset b ~ `offset` (see OffsetPrior): variance 0 corrects every range
  // by offset.mean_m; variance > 0 estimates b with the position (Fix::offset_m and its
  // variance); variance +inf (kFreeOffset) estimates it from the ranges alone. A non-finite mean
  // or a negative or NaN variance gives FixStatus::kInvalidOptions.
  Fix solve(const AnchorRange* ranges, std::size_t count, const OffsetPrior& offset) const noexcept;

  template <class Container>
  Fix solve(const Container& ranges) const noexcept {
    return solve(ranges.data(), ranges.size());
  }
  template <class Container>
  Fix solve(const Container& ranges, const OffsetPrior& offset) const noexcept {
    return solve(ranges.data(), ranges.size(), offset);
  }

 private:
  Options options_;
  const char* invalid_reason_ = nullptr;
  // chi-square upper quantiles at options.outlier_false_alarm, indexed by degrees of freedom.
  std::array<double, kMaxAnchors + 1> chi2_threshold_{};
};

}  // namespace uwb::localization
