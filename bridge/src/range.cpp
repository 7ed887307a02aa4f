#include "uwb/bridge/range.hpp"

#include <cmath>

namespace uwb::bridge {

std::optional<double> RangeCorrection::distance(double raw_m) const {
  const double d = raw_m * scale + offset;
  if (!std::isfinite(d) || d < 0.0) return std::nullopt;
  return d;
}

double RangeCorrection::stddev(double raw_sd_m) const {
  const double s = raw_sd_m * std::fabs(scale);
  return std::isfinite(s) && s > 0.0 ? s : 0.0;
}

}  // namespace uwb::bridge
