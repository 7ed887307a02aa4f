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

  Fix solve(const AnchorRange* ranges, std::size_t count) const noexcept;

  template <class Container>
  Fix solve(const Container& ranges) const noexcept {
    return solve(ranges.data(), ranges.size());
  }

 private:
  Options options_;
  const char* invalid_reason_ = nullptr;
  // chi-square upper quantiles at options.outlier_false_alarm, indexed by degrees of freedom.
  std::array<double, kMaxAnchors + 1> chi2_threshold_{};
};

}  // namespace uwb::localization
