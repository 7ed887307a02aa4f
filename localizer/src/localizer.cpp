// Orchestration of one fix: load and validate ranges, geometry check, linear fix, Gauss-Newton,
// chi-square test with leave-one-out rejection, mirror-ambiguity test, covariance.
#include "uwb/localization/localizer.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "anchor_geometry.hpp"
#include "gauss_newton.hpp"
#include "outlier_search.hpp"
#include "range_set.hpp"
#include "uwb/localization/chi_square.hpp"

namespace uwb::localization {
namespace {

using detail::RangeSet;
using detail::Solution;
using Thresholds = std::array<double, kMaxAnchors + 1>;

Fix failure(FixStatus status, const char* reason, int dropped) noexcept {
  Fix fix;
  fix.ok = false;
  fix.status = status;
  fix.reason = reason;
  fix.ranges_dropped = dropped;
  return fix;
}

enum class MirrorResult { kUnique, kSwapped, kAmbiguous };

// Reflects the fix across the anchors' best-fit plane (3-D) / line (2-D). When a distinct second
// minimum is found there, the better of the two is kept in `s`; it is ambiguous when the other
// one passes the chi-square test too, and `mixture` then covers both.
template <int D>
MirrorResult mirror_test(const RangeSet& set, int skip, const detail::AnchorGeometry& g,
                         const Options& o, double threshold, Solution<D>& s,
                         Eigen::Matrix<double, D, D>& mixture) noexcept {
  const double height = (s.position - g.centroid).dot(g.normal);
  const Eigen::Vector3d mirrored = s.position - 2.0 * height * g.normal;
  if (detail::mahalanobis2<D>(s, mirrored) <= detail::kDistinct2) return MirrorResult::kUnique;
  // Cheap gate: a mirror image far worse than any consistent fix cannot become one.
  if (detail::chi2_at(set, skip, mirrored) > 10.0 * threshold + 100.0) return MirrorResult::kUnique;
  Solution<D> other = detail::gauss_newton<D>(set, skip, mirrored, o.max_iterations);
  if (!other.observable || !other.converged ||
      detail::mahalanobis2<D>(s, other.position) <= detail::kDistinct2) {
    return MirrorResult::kUnique;
  }
  MirrorResult result = MirrorResult::kUnique;
  if (other.at.chi2 < s.at.chi2) {
    std::swap(s, other);
    result = MirrorResult::kSwapped;
  }
  if (other.at.chi2 > threshold) return result;
  detail::MixtureCovariance<D> both(s);
  both.add(other);
  mixture = both.covariance();
  return MirrorResult::kAmbiguous;
}

// The mirror step of a fix: false when the mirror image fits as well and the options refuse
// that; else `s` is the better of the two and, when both fit, `ambiguous` is set and
// `ambiguous_covariance` covers them (and any outlier rivals already in it).
template <int D>
bool resolve_mirror(const RangeSet& set, int skip, const detail::AnchorGeometry& g,
                    const Options& o, double threshold, Solution<D>& s, bool& ambiguous,
                    Eigen::Matrix<double, D, D>& ambiguous_covariance) noexcept {
  Eigen::Matrix<double, D, D> mixture;
  if (mirror_test<D>(set, skip, g, o, threshold, s, mixture) != MirrorResult::kAmbiguous) {
    return true;
  }
  if (o.refuse_ambiguous) return false;
  ambiguous_covariance =
      ambiguous ? Eigen::Matrix<double, D, D>(ambiguous_covariance + mixture - s.covariance)
                : mixture;
  ambiguous = true;
  return true;
}

// Marginal variance of b' at the solution: Var(b' | p) + (db'/dp) Cov(p) (db'/dp)^T, with
// b' = -k sum w_i e_i and db'/dp = -k h (see gauss_newton.hpp).
template <int D>
double offset_variance(const Solution<D>& s, const Eigen::Matrix<double, D, D>& covariance) noexcept {
  const double k = s.at.offset_gain;
  const Eigen::Matrix<double, D, 1>& h = s.at.offset_coupling;
  return k + k * k * h.dot(detail::times<D>(covariance, h));
}

// A fix as the steps of solve_in leave it: solution `s` over `*set` less `skip` (-1 = none).
template <int D>
struct FinalFit {
  Solution<D> s;
  const RangeSet* set = nullptr;
  int skip = -1;
  int dof = 0;
  detail::OutlierDecision<D> outlier;
  bool ambiguous = false;  // other solutions fit too and the caller wants a fix anyway
  Eigen::Matrix<double, D, D> ambiguous_covariance;
};

// The published fix from `f` (`set`: all usable ranges, for the rejected indices).
template <int D>
Fix assemble_fix(const FinalFit<D>& f, const RangeSet& set, const AnchorRange* input,
                 double threshold, int dropped, double prior_mean) noexcept {
  const Solution<D>& s = f.s;
  const bool consistent = s.at.chi2 <= threshold;
  Eigen::Matrix<double, D, D> covariance = f.ambiguous ? f.ambiguous_covariance : s.covariance;
  if (!consistent) covariance *= s.at.chi2 / f.dof;

  Fix fix;
  fix.ok = true;
  fix.status = FixStatus::kOk;
  fix.reason = f.ambiguous ? "other solutions fit as well; the covariance is widened to cover them"
               : !consistent ? "residuals too large for the stated noise; covariance scaled by "
                               "chi2/dof"
               : f.outlier.count > 1 ? "an outlier could not be named: all candidate ranges left out"
               : f.outlier.count == 1 ? "one range rejected as an outlier"
                                      : "";
  fix.position = s.position;
  fix.covariance.setZero();
  fix.covariance.template topLeftCorner<D, D>() = covariance;
  fix.anchors_used = f.set->count - (f.skip >= 0 ? 1 : 0);
  fix.ranges_dropped = dropped;
  fix.residual_rms = std::sqrt(s.at.sum_sq / fix.anchors_used);
  fix.chi2 = s.at.chi2;
  fix.dof = f.dof;
  fix.consistent = consistent;
  fix.ambiguous = f.ambiguous;
  fix.iterations = s.iterations;
  fix.offset_m = prior_mean + s.at.offset;
  fix.offset_variance_m2 = offset_variance<D>(s, covariance);
  fix.rejected_count = f.outlier.count;
  for (int k = 0; k < f.outlier.count; ++k) {
    const std::size_t index = set.input_index[f.outlier.indices[k]];
    fix.rejected_indices[k] = index;
    fix.rejected_anchor_ids[k] = input[index].anchor_id;
  }
  if (f.outlier.count > 0) {
    fix.rejected_index = fix.rejected_indices[0];
    fix.rejected_anchor_id = fix.rejected_anchor_ids[0];
  }
  return fix;
}

// The outlier step, for a fix over all of `set` that failed the chi-square test: leaves out what
// search_outlier names (several: `reduced` holds the rest). False when the outlier cannot be
// named and the options refuse that.
template <int D>
bool leave_out_outliers(const RangeSet& set, const Options& o, const Thresholds& threshold,
                        RangeSet& reduced, FinalFit<D>& f) noexcept {
  using Kind = typename detail::OutlierDecision<D>::Kind;
  detail::OutlierDecision<D>& outlier = f.outlier;
  outlier = detail::search_outlier<D>(set, o, f.s, threshold);
  Solution<D> without;
  if (outlier.kind == Kind::kSeveral) {
    // Leave out every candidate; when the rest cannot be solved (e.g. collinear), it is
    // unnameable after all.
    detail::copy_without(set, outlier.indices.data(), outlier.count, reduced);
    if (!detail::solve_subset<D>(reduced, -1, o, without)) {
      outlier.kind = Kind::kUnnameable;
      outlier.count = 1;
    }
  }
  if (outlier.kind == Kind::kUnnameable) {
    if (o.refuse_ambiguous) return false;
    f.ambiguous = true;
    // Which range is the outlier cannot be told: the mixture's mean (the minimum-mean-square
    // estimate) rather than its likeliest member, with the covariance about that mean.
    const Eigen::Matrix<double, D, 1> shift = outlier.mixture_shift;
    f.s = outlier.single;
    f.s.position.template head<D>() += shift;
    f.ambiguous_covariance = outlier.mixture_covariance - shift * shift.transpose();
    f.skip = outlier.indices[0];
    f.dof -= 1;
  } else if (outlier.kind == Kind::kSingle) {
    f.s = outlier.single;
    f.skip = outlier.indices[0];
    f.dof -= 1;
  } else if (outlier.kind == Kind::kSeveral) {
    f.s = without;
    f.set = &reduced;
    f.dof = detail::degrees_of_freedom<D>(set, reduced.count);
  }
  return true;
}

template <int D>
Fix solve_in(const RangeSet& set, const AnchorRange* input, const Options& o,
             const Thresholds& threshold, int dropped, double prior_mean) noexcept {
  if (set.count < 3) {
    return failure(FixStatus::kTooFewAnchors, "fewer than 3 usable anchors", dropped);
  }
  // A 3-D height prior makes coplanar anchors usable (z from the prior).
  const bool height_known = D == 3 && detail::pseudo_measurements(set) > 0;
  const detail::AnchorGeometry geometry = detail::anchor_geometry<D>(set, -1);
  if (geometry.degenerate && !height_known) {
    return failure(FixStatus::kUnobservable,
                   D == 3 ? "anchors coplanar (or fewer than 4): z is unobservable in 3-D; use "
                            "dimensions 2 with a known tag_height"
                          : "anchors collinear in the xy-plane: the 2-D fix is unobservable",
                   dropped);
  }
  FinalFit<D> f;
  f.set = &set;
  f.dof = detail::degrees_of_freedom<D>(set, set.count);
  if (f.dof < 0) {
    return failure(FixStatus::kTooFewAnchors, "too few usable anchors for the position and a free tag offset",
                   dropped);
  }
  if (!detail::solve_subset<D>(set, -1, o, f.s)) {
    return failure(FixStatus::kUnobservable, "information matrix singular at the fix", dropped);
  }
  RangeSet reduced;
  if (f.s.at.chi2 > threshold[f.dof] && o.reject_outliers && set.count >= o.outlier_min_anchors &&
      !leave_out_outliers<D>(set, o, threshold, reduced, f)) {
    return failure(FixStatus::kAmbiguous,
                   "a range is an outlier but this geometry cannot tell which one", dropped);
  }
  if (o.check_mirror) {
    const bool same_set = f.set == &set && f.skip < 0;
    const detail::AnchorGeometry g =
        same_set ? geometry : detail::anchor_geometry<D>(*f.set, f.skip);
    if (g.degenerate && !height_known) {
      return failure(FixStatus::kUnobservable,
                     "the anchors left after outlier rejection are coplanar / collinear", dropped);
    }
    if (!g.degenerate && !resolve_mirror<D>(*f.set, f.skip, g, o, threshold[f.dof], f.s,
                                            f.ambiguous, f.ambiguous_covariance)) {
      return failure(FixStatus::kAmbiguous,
                     D == 3 ? "anchors nearly coplanar: the mirror image across their plane "
                              "fits the ranges as well"
                            : "anchors nearly collinear: the mirror image across their line "
                              "fits the ranges as well",
                     dropped);
    }
  }
  if (!f.s.converged && f.s.last_step2 > 1.0) {
    return failure(FixStatus::kNotConverged,
                   "Gauss-Newton still moving by more than one standard deviation", dropped);
  }
  return assemble_fix<D>(f, set, input, threshold[f.dof], dropped, prior_mean);
}

}  // namespace

Localizer::Localizer(const Options& options) : options_(options) {
  invalid_reason_ = validate_options(options_);
  chi2_threshold_[0] = std::numeric_limits<double>::infinity();
  for (int dof = 1; dof <= kMaxAnchors; ++dof) {
    chi2_threshold_[dof] =
        invalid_reason_ ? 0.0 : chi_square_quantile_upper(options_.outlier_false_alarm, dof);
  }
}

Fix Localizer::solve(const AnchorRange* ranges, std::size_t count) const noexcept {
  return solve(ranges, count, OffsetPrior{});
}

Fix Localizer::solve(const AnchorRange* ranges, std::size_t count,
                     const OffsetPrior& offset) const noexcept {
  if (invalid_reason_ != nullptr) return failure(FixStatus::kInvalidOptions, invalid_reason_, 0);
  if (!(std::isfinite(offset.mean_m) && offset.variance_m2 >= 0.0)) {  // (NaN fails too)
    return failure(FixStatus::kInvalidOptions,
                   "offset prior must have a finite mean and a variance >= 0 (+inf: free)", 0);
  }
  RangeSet set;
  const detail::LoadResult load = detail::load_ranges(ranges, count, options_, offset, set);
  if (load.too_many) {
    return failure(FixStatus::kTooManyAnchors, "more than kMaxAnchors (32) usable ranges",
                   load.dropped);
  }
  return options_.dimensions == 2
             ? solve_in<2>(set, ranges, options_, chi2_threshold_, load.dropped, offset.mean_m)
             : solve_in<3>(set, ranges, options_, chi2_threshold_, load.dropped, offset.mean_m);
}

}  // namespace uwb::localization
