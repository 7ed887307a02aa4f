// The wall clock as stamps are compared with it, free of DDS (the nodes' DDS-free parts use it too).
#pragma once

#include <chrono>

namespace uwb::dds {

// Seconds since the epoch.
inline double wall_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// The rules that drop a sample stamped at or before the last one taken (a round, a tag update:
// out of order or repeated) start over instead when that last stamp lies this far ahead of the
// wall clock: the clock was set back (NTP, a manual date), and everything would be dropped.
inline constexpr double kClockSetBackS = 5.0;
inline bool clock_set_back(double last_stamp_s, double wall_now_s) { return last_stamp_s >= wall_now_s + kClockSetBackS; }

}  // namespace uwb::dds
