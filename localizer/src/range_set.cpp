#include "range_set.hpp"

#include <algorithm>
#include <cmath>

namespace uwb::localization::detail {

LoadResult load_ranges(const AnchorRange* ranges, std::size_t count, const Options& options,
                       RangeSet& out) noexcept {
  LoadResult result;
  out.count = 0;
  if (ranges == nullptr) return result;
  const double default_variance = options.default_range_stddev_m * options.default_range_stddev_m;
  for (std::size_t k = 0; k < count; ++k) {
    const AnchorRange& r = ranges[k];
    const bool valid =
        std::isfinite(r.distance_m) && r.distance_m >= 0.0 && r.distance_m <= options.max_range_m &&
        std::isfinite(r.stddev_m) && r.stddev_m >= 0.0 && r.anchor_position.allFinite() &&
        r.anchor_covariance.allFinite() && (r.anchor_covariance.diagonal().array() >= 0.0).all();
    if (!valid) {
      ++result.dropped;
      continue;
    }
    if (out.count == kMaxAnchors) {
      result.too_many = true;
      return result;
    }
    const int i = out.count++;
    out.anchor[i] = r.anchor_position;
    out.distance[i] = r.distance_m;
    // Floor of (1 um)^2 so that a tiny stated stddev cannot give an infinite weight.
    out.range_variance[i] =
        std::max(r.stddev_m > 0.0 ? r.stddev_m * r.stddev_m : default_variance, 1e-12);
    out.inverse_variance[i] = 1.0 / out.range_variance[i];
    out.anchor_covariance[i] = r.anchor_covariance.isZero(0.0) ? nullptr : &r.anchor_covariance;
    out.input_index[i] = k;
  }
  return result;
}

}  // namespace uwb::localization::detail
