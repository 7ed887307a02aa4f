// The one clock of the bridge: monotonic time. Sessions are pure functions of bytes and these time
// points, so tests can script any time line; the poll loop feeds them steady_clock::now().
#pragma once

#include <chrono>

namespace uwb::bridge {

using Clock = std::chrono::steady_clock;
using TimePoint = Clock::time_point;
using Duration = Clock::duration;

}  // namespace uwb::bridge
