#include "uwb/dds/stamp.hpp"

namespace uwb::dds {

builtin_interfaces::msg::Time to_stamp(std::chrono::system_clock::time_point t) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  builtin_interfaces::msg::Time stamp;
  stamp.sec(static_cast<int32_t>(ns / 1000000000));
  stamp.nanosec(static_cast<uint32_t>(ns % 1000000000));
  return stamp;
}

double to_seconds(const builtin_interfaces::msg::Time& t) { return t.sec() + 1e-9 * t.nanosec(); }

std_msgs::msg::Header make_header(const std::string& frame_id, const builtin_interfaces::msg::Time& stamp) {
  std_msgs::msg::Header h;
  h.stamp(stamp);
  h.frame_id(frame_id);
  return h;
}

}  // namespace uwb::dds
