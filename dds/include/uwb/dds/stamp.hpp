// Time stamps and headers in ROS 2's types.
#pragma once

#include <chrono>
#include <string>

#include <builtin_interfaces/msg/Time.h>
#include <std_msgs/msg/Header.h>

#include "uwb/dds/wall_clock.hpp"

namespace uwb::dds {

builtin_interfaces::msg::Time to_stamp(std::chrono::system_clock::time_point t);
inline builtin_interfaces::msg::Time now_stamp() { return to_stamp(std::chrono::system_clock::now()); }
double to_seconds(const builtin_interfaces::msg::Time& t);
std_msgs::msg::Header make_header(const std::string& frame_id,
                                  const builtin_interfaces::msg::Time& stamp = now_stamp());

}  // namespace uwb::dds
