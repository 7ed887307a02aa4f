// Gauss-Newton refinement of the tag position over the free coordinates (x, y, z in 3-D; x, y in
// 2-D with z fixed), weights 1 / (stddev^2 + u^T Sigma_anchor u) re-evaluated at every iterate,
// step halving when the cost rises. The information matrix at the solution gives the covariance.
#pragma once

#include <algorithm>
#include <cmath>

#include "range_set.hpp"
#include "spd_inverse.hpp"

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

// One pass over the ranges: residuals, chi-square, and the information matrix and gradient over
// the D free coordinates (scalar accumulators over the lower triangle: this is the hot loop).
template <int D>
void evaluate(const RangeSet& set, int skip, const Eigen::Vector3d& p,
              Evaluation<D>& out) noexcept {
  double chi2 = 0.0, sum_sq = 0.0;
  double h00 = 0.0, h10 = 0.0, h11 = 0.0, h20 = 0.0, h21 = 0.0, h22 = 0.0;
  double g0 = 0.0, g1 = 0.0, g2 = 0.0;
  const double px = p.x(), py = p.y(), pz = p.z();
  for (int i = 0; i < set.count; ++i) {
    if (i == skip) continue;
    const Eigen::Vector3d& a = set.anchor[i];
    const double dx = px - a.x(), dy = py - a.y(), dz = pz - a.z();
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double e = r - set.distance[i];
    sum_sq += e * e;
    if (!(r > 1e-9)) {  // tag on the anchor: no line of sight direction, range term only
      chi2 += e * e * set.inverse_variance[i];
      continue;
    }
    const double inv_r = 1.0 / r;
    const double ux = dx * inv_r, uy = dy * inv_r, uz = dz * inv_r;
    const double w = set.anchor_covariance[i] == nullptr
                         ? set.inverse_variance[i]
                         : 1.0 / range_variance_along(set, i, Eigen::Vector3d(ux, uy, uz));
    const double we = w * e;
    chi2 += we * e;
    const double wx = w * ux, wy = w * uy;
    h00 += wx * ux;
    h10 += wx * uy;
    h11 += wy * uy;
    g0 += we * ux;
    g1 += we * uy;
    if constexpr (D == 3) {
      h20 += wx * uz;
      h21 += wy * uz;
      h22 += w * uz * uz;
      g2 += we * uz;
    }
  }
  out.chi2 = chi2;
  out.sum_sq = sum_sq;
  if constexpr (D == 3) {
    out.information << h00, h10, h20, h10, h11, h21, h20, h21, h22;
    out.gradient << g0, g1, g2;
  } else {
    out.information << h00, h10, h10, h11;
    out.gradient << g0, g1;
  }
}

template <int D>
struct Solution {
  bool observable = false;  // information matrix positive definite
  bool converged = false;   // last step below kConvergedStep standard deviations
  double last_step2 = 0.0;  // Mahalanobis length^2 of the last step
  int iterations = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Evaluation<D> at;                        // at (a negligible step before) position
  Eigen::Matrix<double, D, D> covariance;  // at.information^-1 when observable
};

// |step|^2 in the metric of the information matrix, i.e. in standard deviations squared.
inline constexpr double kConvergedStep2 = 1e-4;  // step below 0.01 standard deviations

template <int D>
Solution<D> gauss_newton(const RangeSet& set, int skip, const Eigen::Vector3d& start,
                         int max_iterations) noexcept {
  using VecD = Eigen::Matrix<double, D, 1>;
  Solution<D> s;
  s.position = start;
  evaluate<D>(set, skip, s.position, s.at);
  Evaluation<D> trial;
  for (;;) {
    if (!spd_inverse(s.at.information, s.covariance)) {
      s.observable = false;
      return s;
    }
    s.observable = true;
    const VecD step = -times(s.covariance, s.at.gradient);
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
