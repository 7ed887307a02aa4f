// A map in the paper's gauge, read as its shape.
//
// A calibrator without fixed anchors publishes its map in the paper's gauge: anchor 0 at the
// origin, anchor 1 on +x (in 3-D, anchor 2 in the xy-plane). Each anchor's covariance then says
// where it is relative to anchors 0 and 1: a far anchor carries the uncertainty of the frame's
// direction (where anchor 1 really is), often most of its variance. No range sees that part: a
// rigid motion of the whole map moves the tag with it and leaves every range unchanged. Taken
// anchor by anchor, as a fix must take them, those covariances make the localizer discount the far
// anchors' ranges for an error the ranges do not have.
//
// shape_covariances() reads them back as the shape's uncertainty. It models each anchor's error
// about the anchors' best-fit frame as independent and isotropic over the solved coordinates,
// e_j ~ N(0, s_j^2 I), whose image in the gauge is g = (I - G (K G)^-1 K) e, with G the rigid
// motions of the map at its anchors (translations, rotations about the centroid) and K the
// coordinates the gauge fixes. It fits the s_j^2 >= 0 to the given covariance blocks (non-negative
// least squares over their entries) and returns s_j^2 I for each anchor (in 2-D with z's variance
// as given). A tag fixed against those
// is fixed, and its covariance stated, relative to the anchors as a whole: the frame in which a map
// made from ranges alone can be compared with anything (after aligning it by its anchors).
#pragma once

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace uwb::localization {

struct MapAnchor {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  bool is_fixed = false;  // Anchor.is_fixed: the map frame is the fixed anchors', not a gauge
};

// 2 or 3 when `anchors` (in the map's order) are in the paper's gauge: anchor 0 at the origin with
// zero covariance, anchor 1 on +x known only along x (and, in 3-D, anchor 2 in the xy-plane known
// only in it), some other anchor uncertain in x and y (and z: 3-D); 0 otherwise (an anchor
// is_fixed, a survey, a map without covariances, fewer than 3 anchors). A planar gauge whose z carries a
// variance (heights of a near-planar 3-D round, anchor 1's z among them) is 2: its z is kept.
int gauge_dimensions(const std::vector<MapAnchor>& anchors);

// The anchors' covariances as the shape's (see above), in the map's order; nullopt when the map is
// not in the gauge (gauge_dimensions() == 0), and then its covariances are to be used as they are.
std::optional<std::vector<Eigen::Matrix3d>> shape_covariances(const std::vector<MapAnchor>& anchors);

}  // namespace uwb::localization
