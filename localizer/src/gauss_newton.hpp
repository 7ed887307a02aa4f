// Gauss-Newton refinement of the tag position over the free coordinates (x, y, z in 3-D; x, y in
// 2-D with z fixed), weights 1 / (stddev^2 + u^T Sigma_anchor u) re-evaluated at every iterate,
// step halving when the cost rises. The information matrix at the solution gives the covariance.
#pragma once

#include "range_set.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

namespace uwb::localization::detail {

template <int D>
struct Evaluation {
  double chi2 = 0.0;    // sum w_i e_i^2, e_i = |p - a_i| - d_i
  double sum_sq = 0.0;  // sum e_i^2
  Eigen::Matrix<double, D, D> information = Eigen::Matrix<double, D, D>::Zero();  // sum w u u^T
  Eigen::Matrix<double, D, 1> gradient = Eigen::Matrix<double, D, 1>::Zero();     // sum w e u
};

// Cost only: for quick comparisons (mirror test).
inline double chi2_at(const RangeSet& set, int skip, const Eigen::Vector3d& p) noexcept {
  double chi2 = 0.0;
  for (int i = 0; i < set.count; ++i) {
    if (i == skip) continue;
    const Eigen::Vector3d delta = p - set.anchor[i];
    const double r = delta.norm();
    const Eigen::Vector3d u = r > 1e-9 ? Eigen::Vector3d(delta / r) : Eigen::Vector3d::Zero();
    const double e = r - set.distance[i];
    chi2 += e * e / range_variance_along(set, i, u);
  }
  return chi2;
}

template <int D>
void evaluate(const RangeSet& set, int skip, const Eigen::Vector3d& p, Evaluation<D>& out) noexcept {
  out.chi2 = 0.0;
  out.sum_sq = 0.0;
  out.information.setZero();
  out.gradient.setZero();
  for (int i = 0; i < set.count; ++i) {
    if (i == skip) continue;
    const Eigen::Vector3d delta = p - set.anchor[i];
    const double r = delta.norm();
    const double e = r - set.distance[i];
    out.sum_sq += e * e;
    if (!(r > 1e-9)) {  // tag on the anchor: no line of sight direction, range term only
      out.chi2 += e * e / set.range_variance[i];
      continue;
    }
    const Eigen::Vector3d u = delta / r;
    const double w = 1.0 / range_variance_along(set, i, u);
    out.chi2 += w * e * e;
    const Eigen::Matrix<double, D, 1> ud = u.template head<D>();
    out.information.noalias() += w * ud * ud.transpose();
    out.gradient += (w * e) * ud;
  }
}

template <int D>
struct Solution {
  bool observable = false;   // information matrix positive definite
  bool converged = false;    // last step below kConvergedStep standard deviations
  double last_step2 = 0.0;   // Mahalanobis length^2 of the last step
  int iterations = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Evaluation<D> at;          // at (a negligible step before) position
};

// |step|^2 in the metric of the information matrix, i.e. in standard deviations squared.
inline constexpr double kConvergedStep2 = 1e-6;

// Information matrix positive definite, with no direction (numerically) without information.
template <int D>
bool positive_definite(const Eigen::LLT<Eigen::Matrix<double, D, D>>& llt,
                       const Eigen::Matrix<double, D, D>& information) noexcept {
  if (llt.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, D, 1> pivots = llt.matrixLLT().diagonal();
  const double smallest = pivots.minCoeff();
  return smallest * smallest > 1e-12 * information.diagonal().maxCoeff();
}

template <int D>
Solution<D> gauss_newton(const RangeSet& set, int skip, const Eigen::Vector3d& start,
                         int max_iterations) noexcept {
  using VecD = Eigen::Matrix<double, D, 1>;
  using MatD = Eigen::Matrix<double, D, D>;
  Solution<D> s;
  s.position = start;
  evaluate<D>(set, skip, s.position, s.at);
  Evaluation<D> trial;
  for (;;) {
    const Eigen::LLT<MatD> llt(s.at.information);
    if (!positive_definite<D>(llt, s.at.information)) {
      s.observable = false;
      return s;
    }
    s.observable = true;
    const VecD step = -llt.solve(s.at.gradient);
    const double step2 = -step.dot(s.at.gradient);
    s.last_step2 = step2;
    if (step2 < kConvergedStep2) {
      // Take the tiny last step without re-evaluating: the cost falls by the predicted step2.
      s.position.template head<D>() += step;
      s.at.chi2 = std::max(0.0, s.at.chi2 - step2);
      s.converged = true;
      return s;
    }
    if (s.iterations >= max_iterations) return s;
    ++s.iterations;
    double scale = 1.0;
    Eigen::Vector3d candidate = s.position;
    for (int halving = 0; halving < 30; ++halving, scale *= 0.5) {
      candidate.template head<D>() = s.position.template head<D>() + scale * step;
      evaluate<D>(set, skip, candidate, trial);
      if (trial.chi2 <= s.at.chi2) break;
    }
    if (!(trial.chi2 <= s.at.chi2)) {  // no descent along the step: at a minimum to precision
      s.converged = true;
      return s;
    }
    s.position = candidate;
    s.at = trial;
  }
}

}  // namespace uwb::localization::detail
