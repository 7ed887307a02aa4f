// A recorded run as DDS samples: its tag updates as RangeArray (round 0, each range stamped with
// the update's recorded time, offset by kStampBaseS: a zero stamp means "none"), and the key a
// TagFix coming back is matched by.
#pragma once

#include <cstdint>
#include <string>
#include <tuple>

#include <uwb_msgs/msg/RangeArray.h>

#include "real_data.hpp"

namespace uwb::real_data {

inline constexpr double kStampBaseS = 1000.0;

using FixKey = std::tuple<std::uint16_t, std::int32_t, std::uint32_t>;  // tag, sec, nanosec

builtin_interfaces::msg::Time stamp_of(double t_s);
uwb_msgs::msg::RangeArray ranges_of(const TagUpdate& u, const std::string& network);
FixKey key_of(const TagUpdate& u);

}  // namespace uwb::real_data
