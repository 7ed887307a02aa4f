// The calibrator's maps as uwb_msgs/msg/AnchorMap: the one place that maps their fields, for the
// calibrated map (/uwb/anchors) and the odometry-propagated one (/uwb/anchors/propagated).
#pragma once

#include <string>

#include <uwb_msgs/msg/AnchorMap.h>

#include "uwb/calibrator_node/state_file.hpp"

namespace uwb::calibrator_node {

uwb_msgs::msg::Anchor to_message(const calibration::AnchorEstimate& anchor);

// header: now, frame_id = network.
uwb_msgs::msg::AnchorMap to_message(const StoredMap& map, const std::string& network);

}  // namespace uwb::calibrator_node
