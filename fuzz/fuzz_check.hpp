// Helpers shared by the fuzz targets: a hard failure that libFuzzer reports, and a tiny
// deterministic chunker so a target can feed the same bytes in different splits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#define UWB_FUZZ_CHECK(cond)                                                  \
  do {                                                                        \
    if (!(cond)) {                                                            \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                           \
    }                                                                         \
  } while (0)

namespace uwb::bridge::fuzz {

// Chunk lengths 1..max_chunk from a seed (xorshift), so splits vary with the input.
class Chunker {
 public:
  Chunker(uint32_t seed, std::size_t max_chunk) : state_(seed | 1u), max_(max_chunk) {}
  std::size_t next() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return 1 + state_ % max_;
  }

 private:
  uint32_t state_;
  std::size_t max_;
};

inline uint32_t seed_of(const uint8_t* data, std::size_t size) {
  uint32_t h = 2166136261u;  // FNV-1a
  for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 16777619u;
  return h;
}

}  // namespace uwb::bridge::fuzz
