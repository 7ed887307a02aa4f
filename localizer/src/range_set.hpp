// The validated ranges of one fix, copied into fixed-size arrays (no heap).
#pragma once

#include "uwb/localization/types.hpp"

#include <array>
#include <cstddef>

namespace uwb::localization::detail {

struct RangeSet {
  int count = 0;
  std::array<Eigen::Vector3d, kMaxAnchors> anchor;
  std::array<double, kMaxAnchors> distance;
  std::array<double, kMaxAnchors> range_variance;  // stddev^2 (default applied)
  std::array<const Eigen::Matrix3d*, kMaxAnchors> anchor_covariance;  // nullptr when zero
  std::array<std::size_t, kMaxAnchors> input_index;
};

struct LoadResult {
  int dropped = 0;        // invalid inputs left out
  bool too_many = false;  // more than kMaxAnchors valid inputs
};

// Keeps the ranges with finite position, covariance (non-negative diagonal) and stddev >= 0, and
// 0 <= distance <= options.max_range_m. The covariances are referenced, not copied: `ranges` must
// outlive `out`.
LoadResult load_ranges(const AnchorRange* ranges, std::size_t count, const Options& options,
                       RangeSet& out) noexcept;

// Variance of range i at unit line of sight u: stddev^2 + u^T Sigma_anchor u.
inline double range_variance_along(const RangeSet& set, int i, const Eigen::Vector3d& u) noexcept {
  double variance = set.range_variance[i];
  if (const Eigen::Matrix3d* cov = set.anchor_covariance[i]) {
    const double projected = u.dot(*cov * u);
    if (projected > 0.0) variance += projected;
  }
  return variance;
}

}  // namespace uwb::localization::detail
