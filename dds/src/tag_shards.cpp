#include "uwb/dds/tag_shards.hpp"

#include <fmt/format.h>

namespace uwb::dds {

namespace {

// SplitMix64's finaliser: a full-avalanche mix, so that neighbouring tag ids and shard numbers
// get unrelated weights.
uint64_t mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

ShardMask all_shards(int n) {
  if (n <= 0) return 0;
  if (n >= kMaxShards) return ~ShardMask{0};
  return (ShardMask{1} << n) - 1;
}

int shard_of(uint16_t tag, ShardMask alive) {
  int best = -1;
  uint64_t best_weight = 0;
  for (int s = 0; s < kMaxShards; ++s) {
    if ((alive >> s & 1u) == 0) continue;
    const uint64_t weight = mix((uint64_t{tag} << 8) | static_cast<uint64_t>(s));
    if (best < 0 || weight > best_weight) {
      best = s;
      best_weight = weight;
    }
  }
  return best;
}

std::string shard_list(ShardMask mask) {
  std::string out;
  for (int s = 0; s < kMaxShards; ++s)
    if (mask >> s & 1u) out += (out.empty() ? "" : ",") + std::to_string(s);
  return out.empty() ? "none" : out;
}

std::string mask_parameter(ShardMask mask) { return fmt::format("{:016x}", mask); }

std::optional<ShardMask> parse_mask_parameter(const std::string& text) {
  if (text.size() != 16) return std::nullopt;
  ShardMask mask = 0;
  for (char c : text) {
    int digit;
    if (c >= '0' && c <= '9') digit = c - '0';
    else if (c >= 'a' && c <= 'f') digit = c - 'a' + 10;
    else return std::nullopt;
    mask = mask << 4 | static_cast<ShardMask>(digit);
  }
  return mask;
}

}  // namespace uwb::dds
