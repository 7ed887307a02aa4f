// Checks of a solved map that refuse degenerate geometry instead of publishing a wrong map.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace uwb::calibration::detail {

// RMS distance of the points from their best-fit line (dims 2, x,y only) or plane (dims 3).
double weakest_extent(const std::vector<Eigen::Vector3d>& points, int dims);

}  // namespace uwb::calibration::detail
