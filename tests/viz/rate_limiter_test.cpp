// The per-key rate limit of the tags' /tf frames: bounded on average, tolerant of jitter.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "uwb/viz/rate_limiter.hpp"

namespace uwb::viz {
namespace {

TEST(RateLimiter, FirstPassesThenNotWithinHalfAnInterval) {
  RateLimiter limit(10.0);
  EXPECT_DOUBLE_EQ(limit.interval_s(), 0.1);
  EXPECT_TRUE(limit.pass(1, 100.0));
  EXPECT_FALSE(limit.pass(1, 100.04));
  EXPECT_TRUE(limit.pass(2, 100.04)) << "keys are apart";
  EXPECT_TRUE(limit.pass(1, 100.06)) << "half an interval before the slot";
  EXPECT_FALSE(limit.pass(1, 100.1));
  EXPECT_TRUE(limit.pass(1, 100.16));
}

TEST(RateLimiter, UpdatesAsOftenAsTheLimitAllPassDespiteJitter) {
  RateLimiter limit(10.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  int passed = 0;
  for (int i = 0; i < 200; ++i) passed += limit.pass(0x1a01, 0.1 * i + jitter(rng)) ? 1 : 0;
  EXPECT_EQ(passed, 200);
}

TEST(RateLimiter, FasterUpdatesAreBoundedToTheRateOnAverage) {
  RateLimiter limit(10.0);
  int passed = 0;
  double last = -1.0, closest = 1.0;
  for (int i = 0; i < 1000; ++i) {  // 100 Hz for 10 s
    const double t = 0.01 * i;
    if (!limit.pass(3, t)) continue;
    ++passed;
    if (last >= 0.0) closest = std::min(closest, t - last);
    last = t;
  }
  EXPECT_GE(passed, 100);
  EXPECT_LE(passed, 101);
  EXPECT_GE(closest, 0.05 - 1e-9);
  // After a pause, the slots start again from now: no burst of saved-up passes.
  int after_pause = 0;
  for (int i = 0; i < 100; ++i) after_pause += limit.pass(3, 100.0 + 0.001 * i) ? 1 : 0;
  EXPECT_LE(after_pause, 2);
}

TEST(RateLimiter, RateMustBePositiveAndFinite) {
  EXPECT_THROW(RateLimiter(0.0), std::invalid_argument);
  EXPECT_THROW(RateLimiter(-1.0), std::invalid_argument);
  EXPECT_THROW(RateLimiter(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(RateLimiter(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

}  // namespace
}  // namespace uwb::viz
