// Orchestration of one fix: load and validate ranges, geometry check, linear fix, Gauss-Newton,
// chi-square test with leave-one-out rejection, mirror-ambiguity test, covariance.
#include "uwb/localization/localizer.hpp"

#include "anchor_geometry.hpp"
#include "gauss_newton.hpp"
#include "linear_fix.hpp"
#include "range_set.hpp"
#include "uwb/localization/chi_square.hpp"

#include <cmath>
#include <limits>
#include <utility>

namespace uwb::localization {
namespace {

using detail::RangeSet;
using detail::Solution;

// Two solutions closer than this (Mahalanobis length^2, i.e. 3 standard deviations) are one.
constexpr double kDistinct2 = 9.0;

Fix failure(FixStatus status, const char* reason, int dropped) noexcept {
  Fix fix;
  fix.ok = false;
  fix.status = status;
  fix.reason = reason;
  fix.ranges_dropped = dropped;
  return fix;
}

template <int D>
bool solve_subset(const RangeSet& set, int skip, const Options& o, Solution<D>& out) noexcept {
  Eigen::Vector3d start;
  if (!detail::linear_fix<D>(set, skip, o.tag_height, start)) return false;
  out = detail::gauss_newton<D>(set, skip, start, o.max_iterations);
  return out.observable;
}

template <int D>
double mahalanobis2(const Solution<D>& s, const Eigen::Vector3d& other) noexcept {
  const Eigen::Matrix<double, D, 1> d = (other - s.position).template head<D>();
  return d.dot(s.at.information * d);
}

enum class MirrorResult { kUnique, kSwapped, kAmbiguous };

// Reflects the fix across the anchors' best-fit plane (3-D) / line (2-D). When a distinct second
// minimum is found there, the better of the two is kept in `s`; it is ambiguous when the other
// one passes the chi-square test too.
template <int D>
MirrorResult mirror_test(const RangeSet& set, int skip, const Options& o, double threshold,
                         Solution<D>& s) noexcept {
  const detail::AnchorGeometry g = detail::anchor_geometry<D>(set, skip);
  const double height = (s.position - g.centroid).dot(g.normal);
  const Eigen::Vector3d mirrored = s.position - 2.0 * height * g.normal;
  if (mahalanobis2<D>(s, mirrored) <= kDistinct2) return MirrorResult::kUnique;
  // Cheap gate: a mirror image far worse than any consistent fix cannot become one.
  if (detail::chi2_at(set, skip, mirrored) > 10.0 * threshold + 100.0) return MirrorResult::kUnique;
  Solution<D> other = detail::gauss_newton<D>(set, skip, mirrored, o.max_iterations);
  if (!other.observable || mahalanobis2<D>(s, other.position) <= kDistinct2) {
    return MirrorResult::kUnique;
  }
  MirrorResult result = MirrorResult::kUnique;
  if (other.at.chi2 < s.at.chi2) {
    std::swap(s, other);
    result = MirrorResult::kSwapped;
  }
  return other.at.chi2 <= threshold ? MirrorResult::kAmbiguous : result;
}

template <int D>
Fix solve_in(const RangeSet& set, const AnchorRange* input, const Options& o,
             const std::array<double, kMaxAnchors + 1>& threshold, int dropped) noexcept {
  if (set.count < 3) {
    return failure(FixStatus::kTooFewAnchors, "fewer than 3 usable anchors", dropped);
  }
  if (detail::anchor_geometry<D>(set, -1).degenerate) {
    return failure(FixStatus::kUnobservable,
                   D == 3 ? "anchors coplanar (or fewer than 4): z is unobservable in 3-D; use "
                            "dimensions 2 with a known tag_height"
                          : "anchors collinear in the xy-plane: the 2-D fix is unobservable",
                   dropped);
  }
  Solution<D> s;
  if (!solve_subset<D>(set, -1, o, s)) {
    return failure(FixStatus::kUnobservable, "information matrix singular at the fix", dropped);
  }
  int skip = -1;
  int dof = set.count - D;
  bool consistent = s.at.chi2 <= threshold[dof];
  if (!consistent && o.reject_outliers && set.count >= o.outlier_min_anchors) {
    Solution<D> best;
    int best_skip = -1;
    for (int j = 0; j < set.count; ++j) {
      Solution<D> candidate;
      if (!solve_subset<D>(set, j, o, candidate)) continue;
      if (best_skip < 0 || candidate.at.chi2 < best.at.chi2) {
        best = candidate;
        best_skip = j;
      }
    }
    if (best_skip >= 0 && best.at.chi2 <= threshold[dof - 1]) {
      s = best;
      skip = best_skip;
      dof -= 1;
      consistent = true;
    }
  }
  if (o.check_mirror) {
    if (mirror_test<D>(set, skip, o, threshold[dof], s) == MirrorResult::kAmbiguous) {
      return failure(FixStatus::kAmbiguous,
                     D == 3 ? "anchors nearly coplanar: the mirror image across their plane "
                              "fits the ranges as well"
                            : "anchors nearly collinear: the mirror image across their line "
                              "fits the ranges as well",
                     dropped);
    }
    consistent = s.at.chi2 <= threshold[dof];
  }
  if (!s.converged && s.last_step2 > 1.0) {
    return failure(FixStatus::kNotConverged,
                   "Gauss-Newton still moving by more than one standard deviation", dropped);
  }

  using MatD = Eigen::Matrix<double, D, D>;
  const Eigen::LLT<MatD> llt(s.at.information);
  MatD covariance = llt.solve(MatD::Identity());
  if (!consistent) covariance *= s.at.chi2 / dof;

  Fix fix;
  fix.ok = true;
  fix.status = FixStatus::kOk;
  fix.reason = consistent ? (skip >= 0 ? "one range rejected as an outlier" : "")
                          : "residuals too large for the stated noise; covariance scaled by "
                            "chi2/dof";
  fix.position = s.position;
  fix.covariance.setZero();
  fix.covariance.template topLeftCorner<D, D>() = covariance;
  fix.anchors_used = set.count - (skip >= 0 ? 1 : 0);
  fix.ranges_dropped = dropped;
  fix.residual_rms = std::sqrt(s.at.sum_sq / fix.anchors_used);
  fix.chi2 = s.at.chi2;
  fix.dof = dof;
  fix.consistent = consistent;
  fix.iterations = s.iterations;
  if (skip >= 0) {
    fix.rejected_index = set.input_index[skip];
    fix.rejected_anchor_id = input[set.input_index[skip]].anchor_id;
  }
  return fix;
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
  if (invalid_reason_ != nullptr) return failure(FixStatus::kInvalidOptions, invalid_reason_, 0);
  RangeSet set;
  const detail::LoadResult load = detail::load_ranges(ranges, count, options_, set);
  if (load.too_many) {
    return failure(FixStatus::kTooManyAnchors, "more than kMaxAnchors (32) usable ranges",
                   load.dropped);
  }
  return options_.dimensions == 2
             ? solve_in<2>(set, ranges, options_, chi2_threshold_, load.dropped)
             : solve_in<3>(set, ranges, options_, chi2_threshold_, load.dropped);
}

}  // namespace uwb::localization
