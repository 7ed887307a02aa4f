// The emulator's time base: a monotonic clock, passed explicitly so devices can be driven by tests.
#pragma once

#include <chrono>

namespace uwb::sim {

using Clock = std::chrono::steady_clock;
using TimePoint = Clock::time_point;
using Duration = Clock::duration;

inline Duration from_seconds(double s) {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(s));
}
inline double to_seconds(Duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace uwb::sim
