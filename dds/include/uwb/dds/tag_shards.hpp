// Which localizer shard serves a tag (localizer.shards > 1; docs/interfaces.md, Localizer shards).
//
// Rendezvous (highest-random-weight) hashing: every shard alive gets a pseudo-random weight for
// the tag, and the heaviest serves it. Every process that knows the same shards alive computes the
// same owner without talking to the others; when a shard dies only its own tags move (each to the
// shard that was second for it), and when it comes back exactly those tags return to it. The
// shares are even whatever the tag ids are (short addresses, 1..N, anything).
//
// DDS-free: the content filter that the writers of /uwb/ranges evaluate, the localizer's own check
// and the tests use this one function.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace uwb::dds {

// One bit of ShardMask per shard.
inline constexpr int kMaxShards = 64;
// Bit s set: shard s is alive.
using ShardMask = uint64_t;

// Shards 0..n-1 (n in 1..kMaxShards).
ShardMask all_shards(int n);
// The shard of `tag` among those in `alive`; -1 when `alive` is empty.
int shard_of(uint16_t tag, ShardMask alive);
// "0,2" for shards 0 and 2 ("none" when empty): how the log and /diagnostics say it.
std::string shard_list(ShardMask mask);
// The content filter's parameter form of a mask: 16 hex digits; nullopt when `text` is not one.
std::string mask_parameter(ShardMask mask);
std::optional<ShardMask> parse_mask_parameter(const std::string& text);

}  // namespace uwb::dds
