// The ranges on /uwb/ranges as the calibration library takes them. A round's: only
// anchor-anchor ranges, each with at least one sample. The calibrator and `uwb_ctl recalibrate`
// (which replays a bag's rounds offline) share it, so both solve exactly the same input.
#pragma once

#include <vector>

#include <uwb_msgs/msg/RangeArray.h>

#include "uwb/calibration/map_refiner.hpp"
#include "uwb/calibration/types.hpp"

namespace uwb::calibrator_node {

std::vector<calibration::PairRange> round_pairs(const uwb_msgs::msg::RangeArray& round);

// The anchor-tag ranges of a sample as tag updates: one per tag (initiator), stamped with the
// first range's stamp (the header's when it has none).
std::vector<calibration::TagUpdate> tag_updates(const uwb_msgs::msg::RangeArray& ranges);

}  // namespace uwb::calibrator_node
