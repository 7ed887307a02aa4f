// Counts TagFix samples per tag: fixes whose stamp (the time the bridge read the ranges) falls in a
// measurement window, gaps in each tag's stamp sequence, and the latency stamp -> receipt here.
// Thread-safe: the DDS reader thread adds, the main thread reads.
#pragma once

#include <array>
#include <cstdint>
#include <mutex>
#include <utility>
#include <unordered_map>
#include <vector>

namespace uwb::bench {

struct TagTally {
  uint64_t seen = 0;          // every fix, in or out of the window
  uint64_t in_window = 0;
  uint64_t missing = 0;       // inferred from stamp spacing inside the window (> 1.5 periods)
  // Of those: in a gap that touches a takeover window (add_takeover_window), and the fixes that
  // repeat an update already fixed (a stamp not after the tag's last), outside and inside them.
  uint64_t missing_in_takeover = 0;
  uint64_t repeated = 0, repeated_in_takeover = 0;
  double last_stamp_s = 0;
};

struct LatencySummary {
  uint64_t n = 0;
  double p50_ms = 0, p99_ms = 0, max_ms = 0, mean_ms = 0;
};

class FixTally {
 public:
  FixTally(const std::vector<uint16_t>& tags, double rate_hz);

  // Sets the window [begin, end) in Unix seconds; fixes counted so far are not in it.
  void set_window(double begin_s, double end_s);
  // [begin, end) in Unix seconds: a localizer shard killed or restarted, when a tag may be fixed
  // twice or not at all (counted apart: *_in_takeover).
  void add_takeover_window(double begin_s, double end_s);
  // One fix of `tag` stamped `stamp_s`, received at `received_s` (both Unix seconds).
  void add(uint16_t tag, double stamp_s, double received_s);

  // Per takeover window, in the order added: (missing, repeated) counted in it (a gap touching
  // several counts in the first).
  std::vector<std::pair<uint64_t, uint64_t>> takeover_counts() const;
  uint64_t unknown_tags() const;
  std::size_t tags_seen() const;            // tags with at least one fix
  std::vector<TagTally> per_tag() const;    // in the order of the constructor's tags
  LatencySummary latency() const;           // of the fixes in the window
  uint64_t total_seen() const;

 private:
  static constexpr double kBinMs = 0.05;
  static constexpr std::size_t kBins = 200000;  // 10 s; later ones land in the last bin
  mutable std::mutex mutex_;
  double period_s_;
  bool in_takeover(double from_s, double to_s) const;  // [from, to] touches a takeover window
  int takeover_index(double from_s, double to_s) const;  // the first it touches, -1: none
  std::vector<std::pair<uint64_t, uint64_t>> takeover_counts_;
  double begin_s_ = 1e300, end_s_ = 1e300;
  std::vector<std::pair<double, double>> takeovers_;
  std::unordered_map<uint16_t, std::size_t> index_;
  std::vector<TagTally> tally_;
  std::vector<uint32_t> latency_bins_;
  uint64_t latency_n_ = 0;
  double latency_sum_ms_ = 0, latency_max_ms_ = 0;
  uint64_t unknown_ = 0, total_ = 0;
};

}  // namespace uwb::bench
