#include "uwb/localization/crlb.hpp"

#include <limits>

#include "gauss_newton.hpp"
#include "range_set.hpp"
#include "spd_inverse.hpp"
#include "uwb/localization/localizer.hpp"

namespace uwb::localization {
namespace {

template <int D>
Crlb crlb_in(const Eigen::Vector3d& tag, const detail::RangeSet& set) noexcept {
  using MatD = Eigen::Matrix<double, D, D>;
  Crlb out;
  out.trace = std::numeric_limits<double>::infinity();
  MatD fim = MatD::Zero();
  Eigen::Matrix<double, D, 1> coupling = Eigen::Matrix<double, D, 1>::Zero();  // sum w u
  double sum_w = 0.0;
  for (int i = 0; i < set.count; ++i) {
    const Eigen::Vector3d delta = tag - set.anchor[i];
    const double r = delta.norm();
    if (!(r > 1e-9)) continue;
    const Eigen::Vector3d u = delta / r;
    const Eigen::Matrix<double, D, 1> ud = u.template head<D>();
    const double w = 1.0 / detail::range_variance_along(set, i, u);
    fim.noalias() += w * ud * ud.transpose();
    coupling += w * ud;
    sum_w += w;
  }
  // An unknown tag offset b ~ N(., P): the position's share of the joint (p, b) information is
  // the Schur complement F - h h^T / (sum w + 1/P).
  fim.noalias() -= detail::offset_gain(set, sum_w) * coupling * coupling.transpose();
  if constexpr (D == 3) fim(2, 2) += set.height_prior_weight;  // Options::height_prior_sigma_m
  MatD inverse;
  if (!detail::spd_inverse(fim, inverse)) return out;
  out.ok = true;
  out.covariance.template topLeftCorner<D, D>() = inverse;
  out.trace = out.covariance.trace();
  return out;
}

}  // namespace

Crlb crlb(const Eigen::Vector3d& tag, const AnchorRange* ranges, std::size_t count,
          const Options& options, double offset_prior_variance) noexcept {
  Crlb bad;
  bad.trace = std::numeric_limits<double>::infinity();
  if (validate_options(options) != nullptr || !tag.allFinite()) return bad;
  if (!(offset_prior_variance >= 0.0)) return bad;  // NaN too; +inf: a free offset
  detail::RangeSet set;
  Options loose = options;
  loose.max_range_m = std::numeric_limits<double>::max();  // distances are not used here
  OffsetPrior prior;
  prior.variance_m2 = offset_prior_variance;
  if (detail::load_ranges(ranges, count, loose, prior, set).too_many) return bad;
  if (options.dimensions == 2) {
    Eigen::Vector3d planar = tag;
    planar.z() = options.tag_height;
    return crlb_in<2>(planar, set);
  }
  return crlb_in<3>(tag, set);
}

}  // namespace uwb::localization
