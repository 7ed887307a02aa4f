// Regularised incomplete gamma function and its inverse by bisection, for chi-square thresholds.
#include "uwb/localization/chi_square.hpp"

#include <cmath>
#include <limits>

namespace uwb::localization {
namespace {

constexpr double kEpsilon = 1e-16;  // relative size of the last term (series, fraction): double precision
constexpr double kTiny = 1e-300;    // Lentz's guard against a zero denominator, near the smallest double
constexpr int kMaxTerms = 100000;   // bounds both loops should kEpsilon never be reached

// Lower regularised gamma P(a, x) by its power series; accurate for x < a + 1.
double lower_gamma_series(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n < kMaxTerms; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::fabs(term) < std::fabs(sum) * kEpsilon) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Upper regularised gamma Q(a, x) by Legendre's continued fraction (modified Lentz); x >= a + 1.
double upper_gamma_fraction(double a, double x) {
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < kMaxTerms; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < kEpsilon) break;
  }
  return h * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

}  // namespace

double chi_square_upper_tail(double x, int dof) noexcept {
  if (dof < 1 || !(x >= 0.0)) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return 1.0;
  if (std::isinf(x)) return 0.0;
  const double a = 0.5 * dof;
  const double half_x = 0.5 * x;
  if (half_x < a + 1.0) return 1.0 - lower_gamma_series(a, half_x);
  return upper_gamma_fraction(a, half_x);
}

double chi_square_quantile_upper(double upper_tail_probability, int dof) noexcept {
  const double p = upper_tail_probability;
  if (dof < 1 || !(p > 0.0 && p < 1.0)) return std::numeric_limits<double>::quiet_NaN();
  double lo = 0.0;
  double hi = dof + 10.0;
  while (chi_square_upper_tail(hi, dof) > p) {
    lo = hi;
    hi *= 2.0;
  }
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (chi_square_upper_tail(mid, dof) > p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace uwb::localization
