// Which shards one localizer shard takes as alive (localizer.shards > 1), DDS-free.
//
// Itself always, and the others as their presence says (uwb/dds/presence.hpp). For `grace` after
// its start it also counts the shards it has not heard from yet: a shard that starts or restarts
// then serves only its own share while it learns who is there, instead of every tag at once. A
// shard that is really missing is noticed when the grace ends, and its tags are taken then.
#pragma once

#include <chrono>

#include "uwb/dds/tag_shards.hpp"

namespace uwb::localizer_node {

class ShardView {
 public:
  using Clock = std::chrono::steady_clock;
  ShardView(int shard, int shards, Clock::time_point start, Clock::duration grace);

  void set_others_alive(dds::ShardMask others) { others_ = others; }
  dds::ShardMask alive(Clock::time_point now) const;

 private:
  int shard_;
  int shards_;
  Clock::time_point grace_end_;
  dds::ShardMask others_ = 0;
};

}  // namespace uwb::localizer_node
