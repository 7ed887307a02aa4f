// One-line, readable forms of the contract's messages for `uwb_ctl echo`.
#pragma once

#include <string>

#include <uwb_msgs/msg/AnchorMap.h>
#include <uwb_msgs/msg/CalibrationStatus.h>
#include <uwb_msgs/msg/RangeArray.h>
#include <uwb_msgs/msg/TagFix.h>

namespace uwb::ctl {

std::string format_status(const uwb_msgs::msg::CalibrationStatus& s);
std::string format_fix(const uwb_msgs::msg::TagFix& f);
std::string format_ranges(const uwb_msgs::msg::RangeArray& r);
// The map header line only ("map 3 (request 0) 4 anchors, residual 0.031 m").
std::string format_map_line(const uwb_msgs::msg::AnchorMap& m);
// The map as a table: one line per anchor with id, x, y, z and sigma (m).
std::string format_map_table(const uwb_msgs::msg::AnchorMap& m);

}  // namespace uwb::ctl
