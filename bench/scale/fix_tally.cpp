#include "fix_tally.hpp"

#include <algorithm>
#include <cmath>

namespace uwb::bench {

FixTally::FixTally(const std::vector<uint16_t>& tags, double rate_hz)
    : period_s_(1.0 / rate_hz), tally_(tags.size()), latency_bins_(kBins, 0) {
  for (std::size_t i = 0; i < tags.size(); ++i) index_[tags[i]] = i;
}

void FixTally::set_window(double begin_s, double end_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  begin_s_ = begin_s;
  end_s_ = end_s;
}

void FixTally::add_takeover_window(double begin_s, double end_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  takeovers_.emplace_back(begin_s, end_s);
  takeover_counts_.emplace_back(0, 0);
}

bool FixTally::in_takeover(double from_s, double to_s) const { return takeover_index(from_s, to_s) >= 0; }

int FixTally::takeover_index(double from_s, double to_s) const {
  for (std::size_t i = 0; i < takeovers_.size(); ++i)
    if (from_s < takeovers_[i].second && to_s >= takeovers_[i].first) return static_cast<int>(i);
  return -1;
}

std::vector<std::pair<uint64_t, uint64_t>> FixTally::takeover_counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return takeover_counts_;
}

void FixTally::add(uint16_t tag, double stamp_s, double received_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++total_;
  const auto it = index_.find(tag);
  if (it == index_.end()) {
    ++unknown_;
    return;
  }
  TagTally& t = tally_[it->second];
  ++t.seen;
  const bool in = stamp_s >= begin_s_ && stamp_s < end_s_;
  if (in) {
    ++t.in_window;
    // A gap longer than 1.5 periods inside the window: the updates between are missing.
    const double from = std::max(t.last_stamp_s, begin_s_);
    const double gap = stamp_s - from;
    if (t.last_stamp_s > 0 && gap > 1.5 * period_s_) {
      const auto n = static_cast<uint64_t>(std::llround(gap / period_s_)) - 1;
      t.missing += n;
      if (const int w = takeover_index(from, stamp_s); w >= 0) {
        t.missing_in_takeover += n;
        takeover_counts_[static_cast<std::size_t>(w)].first += n;
      }
    }
    if (t.last_stamp_s > 0 && stamp_s <= t.last_stamp_s) {
      if (const int w = takeover_index(stamp_s, stamp_s); w >= 0) {
        ++t.repeated_in_takeover;
        ++takeover_counts_[static_cast<std::size_t>(w)].second;
      } else {
        ++t.repeated;
      }
    }
    const double ms = std::max(0.0, (received_s - stamp_s) * 1e3);
    latency_bins_[std::min(kBins - 1, static_cast<std::size_t>(ms / kBinMs))]++;
    ++latency_n_;
    latency_sum_ms_ += ms;
    latency_max_ms_ = std::max(latency_max_ms_, ms);
  }
  if (stamp_s > t.last_stamp_s) t.last_stamp_s = stamp_s;
}

uint64_t FixTally::unknown_tags() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return unknown_;
}

std::size_t FixTally::tags_seen() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<std::size_t>(std::count_if(tally_.begin(), tally_.end(), [](const TagTally& t) { return t.seen > 0; }));
}

std::vector<TagTally> FixTally::per_tag() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return tally_;
}

uint64_t FixTally::total_seen() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_;
}

LatencySummary FixTally::latency() const {
  std::lock_guard<std::mutex> lock(mutex_);
  LatencySummary s;
  s.n = latency_n_;
  if (latency_n_ == 0) return s;
  s.mean_ms = latency_sum_ms_ / static_cast<double>(latency_n_);
  s.max_ms = latency_max_ms_;
  auto quantile = [&](double q) {
    const auto want = static_cast<uint64_t>(std::ceil(q * static_cast<double>(latency_n_)));
    uint64_t acc = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
      acc += latency_bins_[i];
      if (acc >= want) return (static_cast<double>(i) + 1.0) * kBinMs;  // upper edge of the bin
    }
    return latency_max_ms_;
  };
  s.p50_ms = quantile(0.5);
  s.p99_ms = quantile(0.99);
  return s;
}

}  // namespace uwb::bench
