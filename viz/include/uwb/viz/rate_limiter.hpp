// At most `max_rate_hz` passes per key (e.g. a tag) on average, without losing every
// other update to jitter when updates come about as often as the limit: a pass is allowed from
// half an interval before the key's next slot, and each pass moves that slot one interval on
// (from now, when the key was idle). So passes are never closer than half the interval, and over
// any longer time no more than max_rate_hz a second (plus one).
#pragma once

#include <cstdint>
#include <unordered_map>

namespace uwb::viz {

class RateLimiter {
 public:
  // Throws std::invalid_argument unless max_rate_hz is finite and > 0.
  explicit RateLimiter(double max_rate_hz);

  // True when `key` may pass at `now_s` (seconds of a steady clock); a pass is counted.
  bool pass(uint32_t key, double now_s);

  double interval_s() const { return interval_s_; }

 private:
  double interval_s_;
  std::unordered_map<uint32_t, double> next_slot_s_;
};

}  // namespace uwb::viz
