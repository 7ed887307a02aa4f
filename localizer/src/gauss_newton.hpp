// Gauss-Newton refinement of the tag position over the free coordinates (x, y, z in 3-D; x, y in
// 2-D with z fixed), weights 1 / (stddev^2 + u^T Sigma_anchor u) re-evaluated at every iterate,
// step halving when the cost rises. The information matrix at the solution gives the covariance.
//
// The tag's range offset b' (RangeSet::distance is corrected by the prior mean, so b' has prior
// N(0, P), P = RangeSet::offset_prior_variance) is profiled out rather than solved as a (D+1)-th
// coordinate. For a fixed position the cost
//   c(b') = sum w_i (e_i + b')^2 + b'^2 / P,        e_i = |p - a_i| - d_i,
// is least at b' = -k sum w_i e_i, k = 1 / (sum w_i + 1/P) = P / (1 + P sum w_i), where it is
//   chi2 = sum w_i e_i^2 - k (sum w_i e_i)^2.
// Its gradient in p is sum w_i (e_i + b') u_i = g + b' h (envelope theorem), h = sum w_i u_i, and
// its Gauss-Newton information is the Schur complement H - k h h^T of the joint (p, b')
// information: exactly the joint Gauss-Newton step, and its inverse is the marginal covariance
// of p with b' unknown. P = 0 gives k = 0 and b' = 0: the plain fix; P = inf (a free offset)
// gives k = 1 / sum w_i, b' the weighted mean misfit.
#pragma once

#include <algorithm>
#include <cmath>

#include "range_set.hpp"
#include "spd_inverse.hpp"

namespace uwb::localization::detail {

template <int D>
struct Evaluation {
  double chi2 = 0.0;    // the profile cost above (sum w_i e_i^2 when P = 0)
  double sum_sq = 0.0;  // sum (e_i + b')^2
  double offset = 0.0;  // b' that minimises the cost at this position
  double offset_gain = 0.0;  // k: Var(b') given the position
  Eigen::Matrix<double, D, 1> offset_coupling = Eigen::Matrix<double, D, 1>::Zero();  // h
  Eigen::Matrix<double, D, D> information = Eigen::Matrix<double, D, D>::Zero();  // H - k h h^T
  Eigen::Matrix<double, D, 1> gradient = Eigen::Matrix<double, D, 1>::Zero();     // g + b' h
};

// k = P / (1 + P sum_w): 0 without an offset, 1 / sum_w with a free one (P = inf).
inline double offset_gain(const RangeSet& set, double sum_w) noexcept {
  const double p = set.offset_prior_variance;
  if (offset_free(set)) return sum_w > 0.0 ? 1.0 / sum_w : 0.0;
  return p > 0.0 ? p / (1.0 + p * sum_w) : 0.0;
}

// Cost only: for quick comparisons (mirror test).
inline double chi2_at(const RangeSet& set, int skip, const Eigen::Vector3d& p) noexcept {
  double chi2 = 0.0, sum_w = 0.0, sum_we = 0.0;
  for (int i = 0; i < set.count; ++i) {
    if (i == skip) continue;
    const Eigen::Vector3d delta = p - set.anchor[i];
    const double r = delta.norm();
    const Eigen::Vector3d u = r > 1e-9 ? Eigen::Vector3d(delta / r) : Eigen::Vector3d::Zero();
    const double e = r - set.distance[i];
    const double w = 1.0 / range_variance_along(set, i, u);
    chi2 += w * e * e;
    sum_w += w;
    sum_we += w * e;
  }
  const double dz = p.z() - set.height_prior_mean;
  return chi2 - offset_gain(set, sum_w) * sum_we * sum_we + set.height_prior_weight * dz * dz;
}

// Profiles b' out of the plain sums (see the top of this file).
template <int D>
void profile_offset(const RangeSet& set, double sum_w, double sum_we, double sum_e, int n,
                    Evaluation<D>& out) noexcept {
  const double k = offset_gain(set, sum_w);
  out.offset_gain = k;
  if (k == 0.0) {
    out.offset = 0.0;
    return;
  }
  const double b = -k * sum_we;
  out.offset = b;
  out.chi2 -= k * sum_we * sum_we;
  out.sum_sq += 2.0 * b * sum_e + n * b * b;
  out.gradient += b * out.offset_coupling;
  out.information.noalias() -= k * out.offset_coupling * out.offset_coupling.transpose();
}

// One pass over the ranges: residuals, chi-square, and the information matrix and gradient over
// the D free coordinates (scalar accumulators over the lower triangle: this is the hot loop).
template <int D>
void evaluate(const RangeSet& set, int skip, const Eigen::Vector3d& p,
              Evaluation<D>& out) noexcept {
  double chi2 = 0.0, sum_sq = 0.0, sum_w = 0.0, sum_we = 0.0, sum_e = 0.0;
  double h00 = 0.0, h10 = 0.0, h11 = 0.0, h20 = 0.0, h21 = 0.0, h22 = 0.0;
  double g0 = 0.0, g1 = 0.0, g2 = 0.0, c0 = 0.0, c1 = 0.0, c2 = 0.0;
  const double px = p.x(), py = p.y(), pz = p.z();
  int n = 0;
  for (int i = 0; i < set.count; ++i) {
    if (i == skip) continue;
    ++n;
    const Eigen::Vector3d& a = set.anchor[i];
    const double dx = px - a.x(), dy = py - a.y(), dz = pz - a.z();
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double e = r - set.distance[i];
    sum_sq += e * e;
    sum_e += e;
    if (!(r > 1e-9)) {  // tag on the anchor: no line of sight direction, range term only
      const double w = set.inverse_variance[i];
      chi2 += e * e * w;
      sum_w += w;
      sum_we += w * e;
      continue;
    }
    const double inv_r = 1.0 / r;
    const double ux = dx * inv_r, uy = dy * inv_r, uz = dz * inv_r;
    const double w = set.anchor_covariance[i] == nullptr
                         ? set.inverse_variance[i]
                         : 1.0 / range_variance_along(set, i, Eigen::Vector3d(ux, uy, uz));
    const double we = w * e;
    chi2 += we * e;
    sum_w += w;
    sum_we += we;
    const double wx = w * ux, wy = w * uy;
    h00 += wx * ux;
    h10 += wx * uy;
    h11 += wy * uy;
    g0 += we * ux;
    g1 += we * uy;
    c0 += wx;
    c1 += wy;
    if constexpr (D == 3) {
      h20 += wx * uz;
      h21 += wy * uz;
      h22 += w * uz * uz;
      g2 += we * uz;
      c2 += w * uz;
    }
  }
  out.chi2 = chi2;
  out.sum_sq = sum_sq;
  if constexpr (D == 3) {
    // The height prior: one more squared residual, (z - mean)^2 * weight.
    const double wz = set.height_prior_weight, dz = pz - set.height_prior_mean;
    out.chi2 += wz * dz * dz;
    h22 += wz;
    g2 += wz * dz;
    out.information << h00, h10, h20, h10, h11, h21, h20, h21, h22;
    out.gradient << g0, g1, g2;
    out.offset_coupling << c0, c1, c2;
  } else {
    out.information << h00, h10, h10, h11;
    out.gradient << g0, g1;
    out.offset_coupling << c0, c1;
    (void)c2;
  }
  profile_offset<D>(set, sum_w, sum_we, sum_e, n, out);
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
      s.at.offset -= s.at.offset_gain * s.at.offset_coupling.dot(step);  // db'/dp = -k h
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
