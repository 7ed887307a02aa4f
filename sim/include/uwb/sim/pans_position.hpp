// The position a tag's PANS firmware reports: a least-squares fix from the anchor positions it
// knows and its distances (Levenberg damping, so coplanar anchors keep z in their plane).
#pragma once

#include <vector>

#include "uwb/sim/pans_format.hpp"

namespace uwb::sim {

// Needs 3 or more ranges (else invalid). Quality as PANS: 0 when the RMS residual is above 0.5 m,
// 50 with only 3 anchors, else 100 (1 - rms / 0.5), at least 1.
PansFix estimate_pans_position(const std::vector<PansAnchorRange>& ranges,
                               const Eigen::Vector3d& initial_guess);

}  // namespace uwb::sim
