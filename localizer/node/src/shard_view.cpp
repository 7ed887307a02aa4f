#include "uwb/localizer_node/shard_view.hpp"

#include <stdexcept>
#include <string>

namespace uwb::localizer_node {

ShardView::ShardView(int shard, int shards, Clock::time_point start, Clock::duration grace)
    : shard_(shard), shards_(shards), grace_end_(start + grace) {
  if (shards < 1 || shards > dds::kMaxShards || shard < 0 || shard >= shards)
    throw std::invalid_argument("shard " + std::to_string(shard) + " of " + std::to_string(shards) +
                                ": expected 0 <= shard < shards <= " + std::to_string(dds::kMaxShards));
}

dds::ShardMask ShardView::alive(Clock::time_point now) const {
  const dds::ShardMask all = dds::all_shards(shards_);
  const dds::ShardMask self = dds::ShardMask{1} << shard_;
  if (now < grace_end_) return all;
  return self | (others_ & all);
}

}  // namespace uwb::localizer_node
