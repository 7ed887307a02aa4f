// Expressing positions in the map frame of docs/interfaces.md (The map frame).
#pragma once

#include "uwb/calibration/types.hpp"

#include <Eigen/Core>

#include <vector>

namespace uwb::calibration {

// Moves ground-truth positions (one per anchor, `anchors` order) into the frame the calibrator
// reports in, so estimates and truth compare like with like:
// - no fixed anchors: the paper's gauge (anchor 0 at the origin, anchor 1 on +x, anchor 2 at +y;
//   3-D: anchor 2 in the xy-plane at +y, anchor 3 at +z). In 2-D only x,y move; z stays.
// - fixed anchors: the input must already be in their frame; where they leave a mirror image
//   (2-D: two, or collinear; 3-D: three, or coplanar) the others are put to the left of the line
//   first->second fixed anchor (2-D), or on the side (p2-p1)x(p3-p1) points to (3-D); when they
//   lie on both sides, their centroid decides (noise can then pick either image: avoid it).
//   One fixed anchor (2-D or 3-D): the paper's gauge translated to it, the others taken in order
//   (the first non-fixed anchor on +x from it, ...). Two fixed anchors in 3-D: the paper's gauge
//   of [fixed..., others...] turned by the smallest rotation taking +x to first->second fixed.
// Throws std::invalid_argument with the reason on bad input (sizes, fixed without position,
// coincident anchors).
std::vector<Eigen::Vector3d> to_map_frame(const std::vector<AnchorSpec>& anchors,
                                          const std::vector<Eigen::Vector3d>& positions,
                                          int dimensions);

// The same with no fixed anchors: the paper's gauge of `positions` in the given order.
std::vector<Eigen::Vector3d> to_gauge_frame(const std::vector<Eigen::Vector3d>& positions,
                                            int dimensions);

}  // namespace uwb::calibration
