// The baseline the brief asks to beat: a straightforward Ceres set-up (autodiff cost functors,
// default solver options, a fresh problem every call), the paper's trilateration start and gauge.
#pragma once

#include "uwb/calibration/types.hpp"

#include <Eigen/Core>

#include <vector>

namespace uwb::bench {

// Returns the solved 2-D positions (anchor 0 at the origin, anchor 1 on +x).
std::vector<Eigen::Vector2d> naive_ceres_calibrate(const std::vector<calibration::AnchorSpec>& anchors,
                                                   const std::vector<calibration::PairRange>& ranges);

}  // namespace uwb::bench
