// ShardView: which shards a localizer shard takes as alive, during and after its start-up grace.
#include <gtest/gtest.h>

#include "uwb/localizer_node/shard_view.hpp"

namespace {
using uwb::localizer_node::ShardView;
using namespace std::chrono_literals;

TEST(ShardView, CountsEveryShardDuringTheGraceThenOnlyThoseAlive) {
  const auto t0 = ShardView::Clock::now();
  ShardView v(1, 3, t0, 1500ms);
  // Starting: nothing heard yet, yet only its own share is taken (the others may be there).
  EXPECT_EQ(v.alive(t0), 0b111u);
  v.set_others_alive(0b001);
  EXPECT_EQ(v.alive(t0 + 1499ms), 0b111u);
  // After the grace: itself and the ones heard from; shard 2 never came, its tags are shared.
  EXPECT_EQ(v.alive(t0 + 1500ms), 0b011u);
  v.set_others_alive(0b101);
  EXPECT_EQ(v.alive(t0 + 2s), 0b111u);
  // A presence from beyond the deployment's shards (another deployment's mistake) is ignored.
  v.set_others_alive(0b11000);
  EXPECT_EQ(v.alive(t0 + 3s), 0b010u);
}

TEST(ShardView, RefusesAShardOutsideTheDeployment) {
  const auto t0 = ShardView::Clock::now();
  EXPECT_THROW(ShardView(3, 3, t0, 1s), std::invalid_argument);
  EXPECT_THROW(ShardView(-1, 3, t0, 1s), std::invalid_argument);
  EXPECT_THROW(ShardView(0, 65, t0, 1s), std::invalid_argument);
  EXPECT_NO_THROW(ShardView(63, 64, t0, 1s));
}

}  // namespace
