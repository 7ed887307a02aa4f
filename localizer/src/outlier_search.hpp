// Leave-one-out search for one bad range (NLOS): re-solve without each range in turn and decide
// which to leave out. The decision statistic for "range j is the outlier" is the chi-square drop
// chi2_full - chi2_without_j (chi-square with 1 dof when j is good), plus the consistency of the
// subset. Leaving out j instead of the best candidate is a rival explanation when its chi-square
// is within the 1-dof threshold of the best (likelihood ratio) and it puts the tag at a distinct
// place: the data then cannot name the outlier, and all of those ranges are left out (or the fix
// is refused when too few would remain).
#pragma once

#include <array>
#include <cmath>

#include "gauss_newton.hpp"
#include "linear_fix.hpp"
#include "range_set.hpp"

namespace uwb::localization::detail {

// Two solutions closer than this (Mahalanobis length^2, i.e. 3 standard deviations) are one.
inline constexpr double kDistinct2 = 9.0;
// A rival outlier explanation must move the fix by more than 5 standard deviations.
inline constexpr double kRivalDistinct2 = 25.0;

template <int D>
bool solve_subset(const RangeSet& set, int skip, const Options& o, Solution<D>& out) noexcept {
  Eigen::Vector3d start;
  // With a height prior in 3-D, start at the prior's height from the planar linear fix (the
  // 3-D one is singular when the anchors are coplanar, which the prior allows).
  const bool planar_start = D == 3 && set.height_prior_weight > 0.0;
  if (!(planar_start ? linear_fix<2>(set, skip, set.height_prior_mean, start)
                     : linear_fix<D>(set, skip, o.tag_height, start))) {
    return false;
  }
  out = gauss_newton<D>(set, skip, start, o.max_iterations);
  return out.observable;
}

template <int D>
double mahalanobis2(const Solution<D>& s, const Eigen::Vector3d& other) noexcept {
  const Eigen::Matrix<double, D, 1> d = (other - s.position).template head<D>();
  return d.dot(times<D>(s.at.information, d));
}

// Covariance about `chosen` of a likelihood-weighted mixture of solutions (weights
// exp(-chi2 / 2)): sum_j w_j (C_j + (p_j - p)(p_j - p)^T). Honest when several fit.
template <int D>
struct MixtureCovariance {
  Eigen::Vector3d chosen;
  double best_chi2;
  double total_weight = 0.0;
  Eigen::Matrix<double, D, D> sum = Eigen::Matrix<double, D, D>::Zero();
  Eigen::Matrix<double, D, 1> sum_shift = Eigen::Matrix<double, D, 1>::Zero();  // sum w_j d_j

  explicit MixtureCovariance(const Solution<D>& best)
      : chosen(best.position), best_chi2(best.at.chi2) {
    add(best);
  }
  void add(const Solution<D>& s) noexcept {
    const double w = std::exp(-0.5 * (s.at.chi2 - best_chi2));
    const Eigen::Matrix<double, D, 1> d = (s.position - chosen).template head<D>();
    sum += w * (s.covariance + d * d.transpose());
    sum_shift += w * d;
    total_weight += w;
  }
  Eigen::Matrix<double, D, D> covariance() const noexcept { return sum / total_weight; }
  // The mixture's mean less `chosen`: its minimum-mean-square-error estimate is chosen + shift,
  // about which its covariance is covariance() - shift shift^T.
  Eigen::Matrix<double, D, 1> shift() const noexcept { return sum_shift / total_weight; }
};

template <int D>
struct OutlierDecision {
  enum class Kind { kNone, kSingle, kSeveral, kUnnameable };
  Kind kind = Kind::kNone;
  int count = 0;                            // ranges to leave out
  std::array<int, kMaxRejected> indices{};  // into the RangeSet; [0] the most likely outlier
  Solution<D> single;  // the solution without indices[0] (kSingle, kUnnameable)
  // About `single`, covering every rival (kSeveral, kUnnameable)
  Eigen::Matrix<double, D, D> mixture_covariance;
  Eigen::Matrix<double, D, 1> mixture_shift;  // the mixture's mean less single.position
};

// Range j reads longer than the fix without it predicts (with that fix's tag offset b'). NLOS
// and multipath only delay the first path: a range that reads short is not explained by them.
template <int D>
bool reads_long(const RangeSet& set, int j, const Solution<D>& without_j) noexcept {
  const double predicted = (without_j.position - set.anchor[j]).norm() + without_j.at.offset;
  return set.distance[j] > predicted;
}

// `full` is the solution over all ranges with chi2 above threshold[dof], dof > 0 (see
// degrees_of_freedom).
template <int D>
OutlierDecision<D> search_outlier(const RangeSet& set, const Options& o, const Solution<D>& full,
                                  const std::array<double, kMaxAnchors + 1>& threshold) noexcept {
  using Kind = typename OutlierDecision<D>::Kind;
  OutlierDecision<D> decision;
  const int dof_subset = degrees_of_freedom<D>(set, set.count - 1);
  std::array<Solution<D>, kMaxAnchors> candidate;
  std::array<bool, kMaxAnchors> solved{};
  int best = -1;
  for (int j = 0; j < set.count; ++j) {
    solved[j] = solve_subset<D>(set, j, o, candidate[j]) &&
                (!o.outliers_long_only || reads_long(set, j, candidate[j]));
    if (solved[j] && (best < 0 || candidate[j].at.chi2 < candidate[best].at.chi2)) best = j;
  }
  if (best < 0) return decision;
  const double best_chi2 = candidate[best].at.chi2;
  const bool best_consistent = best_chi2 <= threshold[dof_subset];
  if (!best_consistent && full.at.chi2 - best_chi2 <= threshold[1]) return decision;

  decision.indices[0] = best;
  decision.count = 1;
  decision.single = candidate[best];
  MixtureCovariance<D> mixture(candidate[best]);
  int rivals = 0;
  for (int j = 0; j < set.count; ++j) {
    if (j == best || !solved[j] || candidate[j].at.chi2 - best_chi2 > threshold[1]) continue;
    if (mahalanobis2<D>(candidate[best], candidate[j].position) <= kRivalDistinct2) continue;
    ++rivals;
    mixture.add(candidate[j]);
    if (decision.count < kMaxRejected) decision.indices[decision.count++] = j;
  }
  decision.mixture_covariance = mixture.covariance();
  decision.mixture_shift = mixture.shift();
  if (rivals == 0) {
    decision.kind = Kind::kSingle;
  } else if (rivals + 1 <= kMaxRejected && set.count - decision.count >= D + 1) {
    decision.kind = Kind::kSeveral;
  } else {
    decision.kind = Kind::kUnnameable;
    decision.count = 1;  // if the caller keeps a fix, it is the best single one
  }
  return decision;
}

}  // namespace uwb::localization::detail
