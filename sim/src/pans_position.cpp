#include "uwb/sim/pans_position.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace uwb::sim {

namespace {
double cost(const std::vector<PansAnchorRange>& r, const Eigen::Vector3d& p) {
  double c = 0.0;
  for (const PansAnchorRange& a : r) {
    const double e = (p - a.position).norm() - a.distance;
    c += e * e;
  }
  return c;
}
}  // namespace

PansFix estimate_pans_position(const std::vector<PansAnchorRange>& ranges,
                               const Eigen::Vector3d& initial_guess) {
  PansFix fix;
  if (ranges.size() < 3 || !initial_guess.allFinite()) return fix;
  Eigen::Vector3d p = initial_guess;
  double c = cost(ranges, p);
  double lambda = 1e-3;
  for (int it = 0; it < 60; ++it) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (const PansAnchorRange& a : ranges) {
      const Eigen::Vector3d d = p - a.position;
      const double n = d.norm();
      if (n < 1e-9) continue;
      const Eigen::Vector3d j = d / n;
      H += j * j.transpose();
      g += j * (n - a.distance);
    }
    const Eigen::Vector3d step = (H + lambda * Eigen::Matrix3d::Identity()).ldlt().solve(-g);
    const Eigen::Vector3d q = p + step;
    const double cq = cost(ranges, q);
    if (cq < c) {
      p = q;
      c = cq;
      lambda = std::max(1e-9, lambda * 0.3);
      if (step.norm() < 1e-7) break;
    } else {
      lambda *= 10.0;
      if (lambda > 1e8) break;
    }
  }
  const double rms = std::sqrt(c / static_cast<double>(ranges.size()));
  fix.valid = p.allFinite();
  fix.position = p;
  if (rms > 0.5) fix.quality = 0;
  else if (ranges.size() == 3) fix.quality = 50;
  else fix.quality = static_cast<uint8_t>(std::clamp(std::lround(100.0 * (1.0 - rms / 0.5)), 1L, 100L));
  return fix;
}

}  // namespace uwb::sim
