// Near-coplanar anchors in 3-D. Anchors mounted at about one height give ranges that hardly see
// the heights: across the plane, a height error changes a range only to second order, so the 3-D
// solve cannot tell a height from noise and the round is refused as coplanar. Where the deployment
// gives every anchor's height, the nearest map that serves is the plane's: the round is solved in
// 2-D (each range taken between anchors at their given heights), and each anchor's z is its height,
// with the height's SD in the covariance, so that a localizer in 3-D knows how little the map says
// about z. In the paper's gauge z is relative to the first anchor's (the origin).
#include "calibrator_impl.hpp"

#include <cmath>

namespace uwb::calibration::detail {

bool heights_known(const std::vector<AnchorSpec>& anchors) {
  for (const AnchorSpec& a : anchors)
    if (!a.height && !a.position) return false;
  return true;
}

Result lift_planar_map(Result planar, const std::vector<AnchorSpec>& anchors, const Options& options,
                       const std::string& why_not_3d) {
  bool gauge = true;
  for (const AnchorSpec& a : anchors) gauge = gauge && !a.fixed;
  const double origin_z = gauge ? planar.anchors.front().position.z() : 0.0;
  const double var = options.near_planar_height_sigma_m * options.near_planar_height_sigma_m;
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
  planar.notes.push_back("3-D anchors near one plane (" + why_not_3d.substr(why_not_3d.find('(') + 1) +
                         ": solved in the plane, each anchor's z its height (SD " +
                         fmt_m(options.near_planar_height_sigma_m) + (gauge ? ", relative to the origin anchor's)" : ")"));
  return planar;
}

}  // namespace uwb::calibration::detail
