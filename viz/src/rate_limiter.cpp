#include "uwb/viz/rate_limiter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uwb::viz {

RateLimiter::RateLimiter(double max_rate_hz) {
  if (!std::isfinite(max_rate_hz) || !(max_rate_hz > 0.0))
    throw std::invalid_argument("rate limit: max_rate_hz must be a finite number > 0");
  interval_s_ = 1.0 / max_rate_hz;
}

bool RateLimiter::pass(uint32_t key, double now_s) {
  const auto it = next_slot_s_.find(key);
  if (it == next_slot_s_.end()) {
    next_slot_s_.emplace(key, now_s + interval_s_);
    return true;
  }
  double& slot = it->second;
  if (now_s < slot - 0.5 * interval_s_) return false;
  slot = std::max(slot, now_s) + interval_s_;
  return true;
}

}  // namespace uwb::viz
