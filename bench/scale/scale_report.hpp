// The results of one bench_scale run and their three forms: JSON, a self-contained markdown
// fragment, and the per-second CSV the plot script reads.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fix_tally.hpp"
#include "proc_sampler.hpp"

namespace uwb::bench {

struct ProcessSummary {
  std::string name;
  uint64_t fixes = 0;      // a localizer's: the fixes of its tags delivered in the window
  double cpu_percent = 0;  // of one core, over the window
  double cpu_s = 0;        // over the window
  double rss_start_mib = 0, rss_end_mib = 0, rss_max_mib = 0;
  double rss_slope_mib_per_min = 0;  // least-squares slope over the window (memory growth)
};

struct ScaleResult {
  std::string command;
  std::string started_utc;
  int anchors = 0, tags = 0, bridges = 0, devices_per_bridge = 0, max_anchors = 0, reader_depth = 0, shards = 1;
  double rate_hz = 0, duration_s = 0;
  double startup_s = 0;          // launch -> every tag had a fix (the window starts there)
  std::size_t tags_up = 0;       // tags with a fix when the window started
  uint64_t fixes_due = 0, fixes_delivered = 0, fixes_missing_gaps = 0;
  // Takeover (--kill-shard): fixes of an update already fixed, and what the takeover windows hold.
  uint64_t fixes_repeated = 0, fixes_missing_in_takeover = 0, fixes_repeated_in_takeover = 0;
  // Per takeover window (the kill's, then the hand-back's): (missing, fixed twice) in it.
  std::vector<std::pair<uint64_t, uint64_t>> takeover_windows;
  int kill_shard = -1;
  bool netns = false;  // the processes ran in network namespaces (hosts), not all on loopback
  double killed_at_s = 0, restarted_at_s = 0;  // into the window
  double returned_at_s = 0;  // the restarted shard's first word on /uwb/localizer/shards (0: none)
  double delivered_ratio = 0;
  double per_tag_min_ratio = 0;
  uint64_t per_tag_min = 0, per_tag_due = 0;
  std::size_t tags_short = 0;    // tags that delivered fewer than due - 1 (one may fall off an edge)
  LatencySummary latency;
  std::vector<ProcessSummary> processes;
  double load_average_start = 0, load_average_end = 0;
  int cores = 0;
  std::string plot_file;         // the PNG as linked from the markdown
};

// The summary of process `index` over samples with t in [begin_s, end_s] (the sampler's axis).
ProcessSummary summarize(const std::string& name, const std::vector<Sample>& samples, std::size_t index,
                         double begin_s, double end_s);

void write_json(const ScaleResult& r, const std::string& file);
void write_markdown(const ScaleResult& r, const std::string& file);
// t_s, window flag, then rss_mib and cpu_percent per process (CPU % over the preceding second).
void write_series_csv(const std::vector<Sample>& samples, const std::vector<std::string>& names, double begin_s,
                      double end_s, const std::string& file);

}  // namespace uwb::bench
