// The one clock of the bridge: monotonic time. Sessions are pure functions of bytes and these time
// points, so tests can script any time line; the poll loop feeds them steady_clock::now().
#pragma once

#include <chrono>

namespace uwb::bridge {

using Clock = std::chrono::steady_clock;
using TimePoint = Clock::time_point;
using Duration = Clock::duration;

// The wall-clock time of a (recent) monotonic time point, for message stamps.
inline std::chrono::system_clock::time_point wall_clock(TimePoint t) {
  const auto age = Clock::now() - t;
  return std::chrono::system_clock::now() - std::chrono::duration_cast<std::chrono::system_clock::duration>(age);
}

}  // namespace uwb::bridge
