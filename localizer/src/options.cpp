#include <cmath>

#include "uwb/localization/localizer.hpp"

namespace uwb::localization {

const char* to_string(FixStatus status) noexcept {
  switch (status) {
    case FixStatus::kOk:
      return "ok";
    case FixStatus::kInvalidOptions:
      return "invalid options";
    case FixStatus::kTooFewAnchors:
      return "too few usable anchors";
    case FixStatus::kTooManyAnchors:
      return "too many anchors";
    case FixStatus::kUnobservable:
      return "position unobservable from this geometry";
    case FixStatus::kAmbiguous:
      return "ambiguous: the mirror image fits as well";
    case FixStatus::kNotConverged:
      return "did not converge";
  }
  return "unknown status";
}

const char* validate_options(const Options& o) noexcept {
  if (o.dimensions != 2 && o.dimensions != 3) return "dimensions must be 2 or 3";
  if (!std::isfinite(o.tag_height)) return "tag_height must be finite";
  if (!(std::isfinite(o.default_range_stddev_m) && o.default_range_stddev_m > 0.0)) {
    return "default_range_stddev_m must be finite and > 0";
  }
  if (!(std::isfinite(o.systematic_sigma_m) && o.systematic_sigma_m >= 0.0)) {
    return "systematic_sigma_m must be finite and >= 0";
  }
  if (!(std::isfinite(o.height_prior_sigma_m) && o.height_prior_sigma_m >= 0.0)) {
    return "height_prior_sigma_m must be finite and >= 0";
  }
  if (o.outlier_min_anchors < o.dimensions + 2 || o.outlier_min_anchors > kMaxAnchors) {
    return "outlier_min_anchors must be at least dimensions + 2 and at most kMaxAnchors";
  }
  if (!(o.outlier_false_alarm > 0.0 && o.outlier_false_alarm < 0.5)) {
    return "outlier_false_alarm must be in (0, 0.5)";
  }
  if (o.max_iterations < 1 || o.max_iterations > 1000) return "max_iterations must be in 1..1000";
  if (!(std::isfinite(o.max_range_m) && o.max_range_m > 0.0)) {
    return "max_range_m must be finite and > 0";
  }
  return nullptr;
}

}  // namespace uwb::localization
