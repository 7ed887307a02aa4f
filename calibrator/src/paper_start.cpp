#include "frame_model.hpp"
#include "initial_guess.hpp"

#include <cmath>

namespace uwb::calibration::detail {

bool paper_start(const std::vector<AnchorSpec>& anchors, int dims, const MeasurementSet& set,
                         std::vector<Eigen::Vector3d>& points, std::string& reason) {
  const std::size_t n = anchors.size();
  std::vector<double> sum(2 * n, 0.0);
  std::vector<int> cnt(2 * n, 0);
  for (const auto& m : set.list) {  // ranges to anchors 0 and 1, both directions averaged
    for (int base = 0; base < 2; ++base) {
      int other = -1;
      if (m.i == base) other = m.j;
      else if (m.j == base) other = m.i;
      if (other < 0) continue;
      sum[static_cast<std::size_t>(base) * n + static_cast<std::size_t>(other)] += m.d;
      ++cnt[static_cast<std::size_t>(base) * n + static_cast<std::size_t>(other)];
    }
  }
  auto dist = [&](int base, std::size_t k, double& out) {
    const std::size_t idx = static_cast<std::size_t>(base) * n + k;
    if (cnt[idx] == 0) return false;
    out = sum[idx] / cnt[idx];
    if (dims == 2) {
      const double dz = planar_height(anchors[static_cast<std::size_t>(base)]) - planar_height(anchors[k]);
      out = std::sqrt(std::max(out * out - dz * dz, 0.0));
    }
    return true;
  };
  double d01 = 0.0;
  if (!dist(0, 1, d01) || d01 <= 0.0) {
    reason = "the Paper method needs the range between anchors " + std::to_string(anchors[0].id) +
             " and " + std::to_string(anchors[1].id);
    return false;
  }
  points.assign(n, Eigen::Vector3d::Zero());
  points[1] = Eigen::Vector3d(d01, 0.0, 0.0);
  const double z0 = anchors[0].height.value_or(0.0);
  for (std::size_t k = 2; k < n; ++k) {
    double d0 = 0.0, d1 = 0.0;
    if (!dist(0, k, d0) || !dist(1, k, d1)) {
      reason = "the Paper method needs ranges from anchors " + std::to_string(anchors[0].id) + " and " +
               std::to_string(anchors[1].id) + " to every anchor; anchor " + std::to_string(anchors[k].id) +
               " lacks one";
      return false;
    }
    const double x = (d0 * d0 - d1 * d1 + d01 * d01) / (2.0 * d01);
    const double y = std::sqrt(std::max(d0 * d0 - x * x, 0.0));
    points[k] = Eigen::Vector3d(x, y, dims == 3 ? anchors[k].height.value_or(z0) - z0 : 0.0);
  }
  return true;
}

}  // namespace uwb::calibration::detail
