// Cramér-Rao lower bound of a tag fix: FIM = sum u_i u_i^T / sigma_i^2 over the free coordinates
// (x, y, z in 3-D; x, y in 2-D with z = tag_height known), with u_i the unit vector from anchor i
// to the tag and sigma_i^2 = stddev_i^2 + systematic^2 + offset variance + u_i^T Sigma_anchor_i u_i
// (stddev 0 = the default). With offset_prior_variance P > 0 the tag's range offset is a nuisance
// parameter with prior variance P (as Localizer::solve with an OffsetPrior of that variance;
// P = +inf: free);
// Options::height_prior_sigma_m adds its information to z in 3-D.
#pragma once

#include <cstddef>

#include "uwb/localization/types.hpp"

namespace uwb::localization {

struct Crlb {
  bool ok = false;  // false: FIM singular (bound infinite) or bad input
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // FIM^-1; 2-D: z row/col 0
  double trace = 0.0;  // bound on E|p_hat - p|^2 in m^2; +inf when !ok
};

// The tag's true position is `tag` (in 2-D its z is replaced by options.tag_height); the ranges'
// distance_m is ignored. Ranges the localizer would drop (non-finite, bad stddev) are skipped.
Crlb crlb(const Eigen::Vector3d& tag, const AnchorRange* ranges, std::size_t count,
          const Options& options, double offset_prior_variance = 0.0) noexcept;

template <class Container>
Crlb crlb(const Eigen::Vector3d& tag, const Container& ranges, const Options& options,
          double offset_prior_variance = 0.0) noexcept {
  return crlb(tag, ranges.data(), ranges.size(), options, offset_prior_variance);
}

}  // namespace uwb::localization
