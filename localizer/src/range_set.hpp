// The validated ranges of one fix, copied into fixed-size arrays (no heap).
#pragma once

#include <array>
#include <cstddef>
#include <limits>

#include "uwb/localization/types.hpp"

namespace uwb::localization::detail {

struct RangeSet {
  int count = 0;
  std::array<Eigen::Vector3d, kMaxAnchors> anchor;
  // distance_m - range_offset_m - the prior's mean offset: the range the tag's position and the
  // remaining offset b' = b - OffsetPrior::mean_m explain.
  std::array<double, kMaxAnchors> distance;
  // stddev^2 (default applied) + systematic_sigma^2 + range_offset_variance
  std::array<double, kMaxAnchors> range_variance;
  std::array<double, kMaxAnchors> inverse_variance;                   // 1 / range_variance
  std::array<const Eigen::Matrix3d*, kMaxAnchors> anchor_covariance;  // nullptr when zero
  std::array<std::size_t, kMaxAnchors> input_index;
  // Prior variance of b' (mean 0): 0 = no offset is estimated; +inf = b' is free (no prior: the
  // ranges alone determine it, at the cost of one degree of freedom). Solvers profile b' out of
  // the cost (see gauss_newton.hpp), so the position is still solved over D coordinates only.
  double offset_prior_variance = 0.0;
  // 3-D height prior z ~ N(height_prior_mean, 1 / height_prior_weight); weight 0 = none.
  double height_prior_mean = 0.0;
  double height_prior_weight = 0.0;
};

// Priors that count as measurements in the chi-square test's degrees of freedom (the offset's
// prior does not: it comes with its own unknown).
inline int pseudo_measurements(const RangeSet& set) noexcept {
  return set.height_prior_weight > 0.0 ? 1 : 0;
}

// The tag's offset is free (no prior): one more unknown that no prior measures.
inline bool offset_free(const RangeSet& set) noexcept {
  return set.offset_prior_variance == std::numeric_limits<double>::infinity();
}

// Degrees of freedom of a fix from `ranges` of the set's ranges: the ranges and the priors that
// count as measurements, less the D coordinates and a free offset.
template <int D>
int degrees_of_freedom(const RangeSet& set, int ranges) noexcept {
  return ranges - D + pseudo_measurements(set) - (offset_free(set) ? 1 : 0);
}

struct LoadResult {
  int dropped = 0;        // invalid inputs left out
  bool too_many = false;  // more than kMaxAnchors valid inputs
};

// Keeps the ranges with finite position, covariance (non-negative diagonal), stddev >= 0, finite
// range offset and offset variance >= 0, and 0 <= distance <= options.max_range_m. The
// covariances are referenced, not copied: `ranges` must outlive `out`. `prior` must be finite
// with variance >= 0 (the caller checks).
LoadResult load_ranges(const AnchorRange* ranges, std::size_t count, const Options& options,
                       const OffsetPrior& prior, RangeSet& out) noexcept;

// Variance of range i at unit line of sight u: stddev^2 + u^T Sigma_anchor u.
inline double range_variance_along(const RangeSet& set, int i, const Eigen::Vector3d& u) noexcept {
  double variance = set.range_variance[i];
  if (const Eigen::Matrix3d* cov = set.anchor_covariance[i]) {
    // u^T C u written out (it sees only the symmetric part of C, so this is exact for any C).
    const Eigen::Matrix3d& c = *cov;
    const double x = u.x(), y = u.y(), z = u.z();
    const double projected = c(0, 0) * x * x + c(1, 1) * y * y + c(2, 2) * z * z +
                             (c(0, 1) + c(1, 0)) * x * y + (c(0, 2) + c(2, 0)) * x * z +
                             (c(1, 2) + c(2, 1)) * y * z;
    if (projected > 0.0) variance += projected;
  }
  return variance;
}

}  // namespace uwb::localization::detail

namespace uwb::localization::detail {

// `set` without the ranges at `removed[0..removed_count)` (indices into `set`).
inline void copy_without(const RangeSet& set, const int* removed, int removed_count,
                         RangeSet& out) noexcept {
  out.count = 0;
  for (int i = 0; i < set.count; ++i) {
    bool keep = true;
    for (int k = 0; k < removed_count; ++k) keep = keep && removed[k] != i;
    if (!keep) continue;
    const int n = out.count++;
    out.anchor[n] = set.anchor[i];
    out.distance[n] = set.distance[i];
    out.range_variance[n] = set.range_variance[i];
    out.inverse_variance[n] = set.inverse_variance[i];
    out.anchor_covariance[n] = set.anchor_covariance[i];
    out.input_index[n] = set.input_index[i];
  }
  out.offset_prior_variance = set.offset_prior_variance;
  out.height_prior_mean = set.height_prior_mean;
  out.height_prior_weight = set.height_prior_weight;
}

}  // namespace uwb::localization::detail
