// Near-coplanar anchors in 3-D. Anchors mounted at about one height give ranges that hardly see
// the heights: across the plane, a height error changes a range only to second order, so the 3-D
// solve cannot tell a height from noise and refuses the round as coplanar. The nearest map that
// serves is the plane's: the round is solved in 2-D, and the covariance says how little the ranges
// told about z.
// - Every anchor's height given: each range is taken between anchors at their heights, and each
//   anchor's z is its height, with Options::near_planar_height_sigma_m in the covariance.
// - Otherwise (and no anchor fixed or surveyed): the anchors are taken in one plane, z = 0. The
//   ranges do not say which way is up, so that plane is the map's xy-plane, as the 3-D gauge's
//   anchors 0-2 make it; an anchor's distance from it, below min_extent_m RMS or the round would
//   have been solved in 3-D, is its z's SD (min_extent_m), and changes a range by d^2 / (2 r):
//   1.5 cm for 0.3 m at 3 m.
// In the paper's gauge z is relative to the first anchor's (the origin).
#include "calibrator_impl.hpp"

#include <cmath>

namespace uwb::calibration::detail {

std::optional<PlaneHeights> plane_heights(const std::vector<AnchorSpec>& anchors, const Options& options) {
  PlaneHeights out;
  out.specs = anchors;
  out.from_heights = true;
  for (const AnchorSpec& a : anchors) out.from_heights = out.from_heights && (a.height || a.position);
  if (out.from_heights) {
    out.sigma_m = options.near_planar_height_sigma_m;
    return out;
  }
  for (const AnchorSpec& a : anchors)
    if (a.fixed || a.position) return std::nullopt;  // their z would not be in the anchors' plane
  for (AnchorSpec& a : out.specs) a.height.reset();
  out.sigma_m = options.min_extent_m;
  return out;
}

Result lift_planar_map(Result planar, const std::vector<AnchorSpec>& anchors, const PlaneHeights& heights,
                       const std::string& why_not_3d) {
  bool gauge = true;
  for (const AnchorSpec& a : anchors) gauge = gauge && !a.fixed;
  const double origin_z = gauge ? planar.anchors.front().position.z() : 0.0;
  const double var = heights.sigma_m * heights.sigma_m;
  // Cov(z_i, z_j): each height errs alone by var; in the gauge each is taken relative to anchor 0's.
  const auto height_covariance = [&](std::size_t i, std::size_t j) {
    if (anchors[i].fixed || anchors[j].fixed) return 0.0;
    if (!gauge) return i == j ? var : 0.0;
    if (i == 0 || j == 0) return 0.0;
    return i == j ? 2.0 * var : var;
  };
  const std::size_t n = planar.anchors.size();
  const bool joint = planar.joint_covariance.rows() == static_cast<Eigen::Index>(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    planar.anchors[i].position.z() -= origin_z;
    planar.anchors[i].covariance(2, 2) = height_covariance(i, i);
    if (!joint) continue;
    for (std::size_t j = 0; j < n; ++j)
      planar.joint_covariance(static_cast<Eigen::Index>(3 * i + 2), static_cast<Eigen::Index>(3 * j + 2)) =
          height_covariance(i, j);
  }
  const std::string z = heights.from_heights ? "each anchor's z its height (SD " + fmt_m(heights.sigma_m)
                                             : "the heights unknown, z in the anchors' plane (SD min_extent_m " +
                                                   fmt_m(heights.sigma_m);
  planar.notes.push_back("3-D anchors near one plane (" + why_not_3d.substr(why_not_3d.find('(') + 1) +
                         ": solved in the plane, " + z + (gauge ? ", relative to the origin anchor's)" : ")"));
  return planar;
}

}  // namespace uwb::calibration::detail
