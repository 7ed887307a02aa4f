#include "range_set.hpp"

#include <algorithm>
#include <cmath>

namespace uwb::localization::detail {

LoadResult load_ranges(const AnchorRange* ranges, std::size_t count, const Options& options,
                       const OffsetPrior& prior, RangeSet& out) noexcept {
  LoadResult result;
  out.count = 0;
  out.offset_prior_variance = prior.variance_m2;
  const double height_sigma = options.dimensions == 3 ? options.height_prior_sigma_m : 0.0;
  out.height_prior_mean = options.tag_height;
  out.height_prior_weight = height_sigma > 0.0 ? 1.0 / (height_sigma * height_sigma) : 0.0;
  if (ranges == nullptr) return result;
  const double default_variance = options.default_range_stddev_m * options.default_range_stddev_m;
  const double systematic_variance = options.systematic_sigma_m * options.systematic_sigma_m;
  for (std::size_t k = 0; k < count; ++k) {
    const AnchorRange& r = ranges[k];
    const bool valid =
        usable_distance(r.distance_m, options) &&
        std::isfinite(r.stddev_m) && r.stddev_m >= 0.0 && r.anchor_position.allFinite() &&
        r.anchor_covariance.allFinite() && (r.anchor_covariance.diagonal().array() >= 0.0).all() &&
        std::isfinite(r.range_offset_m) && std::isfinite(r.range_offset_variance_m2) &&
        r.range_offset_variance_m2 >= 0.0;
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
    out.distance[i] = r.distance_m - r.range_offset_m - prior.mean_m;
    // A tag range is one sample (n = 1): sample variance + the systematic floor + the map's
    // uncertainty of the anchor's offset. Floor of (1 um)^2 so that no weight is infinite.
    const double sample_variance = r.stddev_m > 0.0 ? r.stddev_m * r.stddev_m : default_variance;
    out.range_variance[i] =
        std::max(sample_variance + systematic_variance + r.range_offset_variance_m2, 1e-12);
    out.inverse_variance[i] = 1.0 / out.range_variance[i];
    out.anchor_covariance[i] = r.anchor_covariance.isZero(0.0) ? nullptr : &r.anchor_covariance;
    out.input_index[i] = k;
  }
  return result;
}

}  // namespace uwb::localization::detail
