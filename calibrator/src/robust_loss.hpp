// Robust losses on a whitened residual r (Ceres convention: cost = 1/2 sum rho(r^2)).
#pragma once

#include "uwb/calibration/types.hpp"

#include <cmath>

namespace uwb::calibration::detail {

struct LossSpec {
  Loss kind = Loss::Trivial;
  double scale = 3.0;      // in sigma units
  bool one_sided = false;  // only residuals > 0 (measured longer than the model) are robustified
};

struct LossValue {
  double rho;       // rho(s)
  double d1;        // rho'(s): the IRLS weight
  double d2;        // rho''(s)
};

inline LossValue evaluate_loss(const LossSpec& loss, double r) {
  const double s = r * r;
  if (loss.kind == Loss::Trivial || (loss.one_sided && r < 0.0)) return {s, 1.0, 0.0};
  const double a2 = loss.scale * loss.scale;
  if (loss.kind == Loss::Huber) {
    if (s <= a2) return {s, 1.0, 0.0};
    const double sq = std::sqrt(s);
    return {2.0 * loss.scale * sq - a2, loss.scale / sq, -0.5 * loss.scale / (s * sq)};
  }
  if (loss.kind == Loss::GemanMcClure) {  // bounded: rho -> a^2, so it counts outliers
    const double den = a2 + s;
    const double a4 = a2 * a2;
    return {s * a2 / den, a4 / (den * den), -2.0 * a4 / (den * den * den)};
  }
  if (loss.kind == Loss::Bounded) {  // quadratic inside, 2 a^2 - a^4 / s beyond (C1 at s = a^2)
    if (s <= a2) return {s, 1.0, 0.0};
    const double a4 = a2 * a2;
    return {2.0 * a2 - a4 / s, a4 / (s * s), -2.0 * a4 / (s * s * s)};
  }
  // Cauchy tail beyond the scale, quadratic inside it (so inliers keep full weight and the one-sided
  // variant does not bias the fit): rho = a^2 (1 + log(s / a^2)) for s > a^2, C1 at s = a^2.
  if (s <= a2) return {s, 1.0, 0.0};
  return {a2 * (1.0 + std::log(s / a2)), a2 / s, -a2 / (s * s)};
}

// True when the loss treats this residual as an outlier (beyond its scale on the robust side).
inline bool is_discounted(const LossSpec& loss, double r) {
  if (loss.kind == Loss::Trivial || (loss.one_sided && r < 0.0)) return false;
  return std::abs(r) > loss.scale;
}

}  // namespace uwb::calibration::detail
