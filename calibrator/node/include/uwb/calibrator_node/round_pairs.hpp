// The inter-anchor ranges of a round on /uwb/ranges as the calibration library takes them: only
// anchor-anchor ranges, each with at least one sample. The calibrator and `uwb_ctl recalibrate`
// (which replays a bag's rounds offline) share it, so both solve exactly the same input.
#pragma once

#include <vector>

#include <uwb_msgs/msg/RangeArray.h>

#include "uwb/calibration/types.hpp"

namespace uwb::calibrator_node {

std::vector<calibration::PairRange> round_pairs(const uwb_msgs::msg::RangeArray& round);

}  // namespace uwb::calibrator_node
