#include "statistics.hpp"

#include <algorithm>
#include <cmath>

namespace uwb::study {

double quantile_sorted(const std::vector<double>& s, double q) {
  if (s.empty()) return 0.0;
  const double pos = q * static_cast<double>(s.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, s.size() - 1);
  const double f = pos - static_cast<double>(lo);
  return s[lo] * (1.0 - f) + s[hi] * f;
}

Distribution summarize(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  Distribution d;
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  double sum = 0.0, sq = 0.0;
  for (double x : v) {
    sum += x;
    sq += x * x;
  }
  d.count = static_cast<long>(v.size());
  d.mean = sum / static_cast<double>(v.size());
  d.rms = std::sqrt(sq / static_cast<double>(v.size()));
  d.p50 = quantile_sorted(v, 0.5);
  d.p95 = quantile_sorted(v, 0.95);
  return d;
}

double root_mean(const std::vector<double>& squares) {
  double sum = 0.0;
  long n = 0;
  for (double x : squares)
    if (!std::isnan(x)) {
      sum += x;
      ++n;
    }
  return n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

}  // namespace uwb::study
