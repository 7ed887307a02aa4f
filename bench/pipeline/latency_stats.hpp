// Latency samples of the process benchmarks (bench_pipeline, bench_calibration): nearest-rank
// percentiles and the JSON both write for scripts/performance_report.py (make bench).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace uwb::bench {

struct LatencyStats {
  std::size_t n = 0;
  double p50 = 0, p90 = 0, p99 = 0, max = 0, mean = 0;  // µs
};

// Nearest rank: the smallest sample with at least p of the samples at or below it.
inline double percentile_of_sorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size(), std::max<std::size_t>(rank, 1)) - 1];
}

inline LatencyStats latency_stats(std::vector<double> us) {
  LatencyStats s;
  s.n = us.size();
  if (us.empty()) return s;
  std::sort(us.begin(), us.end());
  s.p50 = percentile_of_sorted(us, 0.50);
  s.p90 = percentile_of_sorted(us, 0.90);
  s.p99 = percentile_of_sorted(us, 0.99);
  s.max = us.back();
  double sum = 0;
  for (double x : us) sum += x;
  s.mean = sum / static_cast<double>(us.size());
  return s;
}

// {"n": .., "p50_us": .., "p90_us": .., "p99_us": .., "max_us": .., "mean_us": .., "samples_us": [..]}
// (samples only when `with_samples`: the plot of the distribution reads them).
inline std::string latency_json(const std::vector<double>& us, bool with_samples) {
  const LatencyStats s = latency_stats(us);
  char head[256];
  std::snprintf(head, sizeof head,
                "{\"n\": %zu, \"p50_us\": %.2f, \"p90_us\": %.2f, \"p99_us\": %.2f, \"max_us\": %.2f, \"mean_us\": %.2f",
                s.n, s.p50, s.p90, s.p99, s.max, s.mean);
  std::string out = head;
  if (with_samples) {
    out += ", \"samples_us\": [";
    char b[32];
    for (std::size_t i = 0; i < us.size(); ++i) {
      std::snprintf(b, sizeof b, "%s%.1f", i ? ", " : "", us[i]);
      out += b;
    }
    out += "]";
  }
  return out + "}";
}

}  // namespace uwb::bench
