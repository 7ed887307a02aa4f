// Counters every parser exposes: what came in, what made it, what was dropped.
#pragma once

#include <cstdint>

namespace uwb::bridge {

struct ParserStats {
  uint64_t bytes = 0;           // bytes fed
  uint64_t bytes_dropped = 0;   // bytes that belonged to nothing valid (garbage, over-long, truncated)
  uint64_t lines = 0;           // complete text lines seen (text protocols)
  uint64_t lines_ignored = 0;   // known informational lines (banners, info, echo)
  uint64_t lines_dropped = 0;   // garbled, truncated or over-long lines
  uint64_t frames_ok = 0;       // rounds / tag updates / TLV replies delivered
  uint64_t frames_dropped = 0;  // rounds / tag updates / TLV replies dropped as broken
};

}  // namespace uwb::bridge
