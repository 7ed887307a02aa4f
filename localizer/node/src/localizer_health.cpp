#include "uwb/localizer_node/localizer_health.hpp"

#include <fmt/format.h>

namespace uwb::localizer_node {
namespace {

void add_counters(dds::Diagnostic& d, const Stats& s) {
  d.add("fixes", std::to_string(s.fixes));
  d.add("tag_updates", std::to_string(s.tag_updates));
  d.add("no_map", std::to_string(s.no_map));
  d.add("too_few_anchors", std::to_string(s.too_few_anchors));
  d.add("unsolved", std::to_string(s.unsolved));
  d.add("outliers_left_out", std::to_string(s.outliers_rejected));
  d.add("invalid_ranges", std::to_string(s.invalid_ranges));
  d.add("stale_updates", std::to_string(s.stale_updates));
  d.add("maps_refused", std::to_string(s.maps_refused));
}

}  // namespace

dds::Diagnostic localizer_health(const LocalizerFacts& f) {
  dds::Diagnostic d;
  d.name = "uwb_localizer: " + f.network;
  d.hardware_id = f.network;
  const double period = f.period_s > 0 ? f.period_s : 1.0;
  const double fix_rate = static_cast<double>(f.now.fixes - f.before.fixes) / period;
  const uint64_t updates = f.now.tag_updates - f.before.tag_updates;
  d.add("fix_rate_hz", fmt::format("{:.1f}", fix_rate));
  d.add("tags", std::to_string(f.tags));
  d.add("calibration_id", f.has_map ? std::to_string(f.now.calibration_id) : "none");
  if (f.shards > 1) {
    d.name += fmt::format(" shard {}", f.shard);
    d.add("shard", std::to_string(f.shard));
    d.add("shards", std::to_string(f.shards));
    d.add("shards_alive", dds::shard_list(f.shards_alive));
    d.add("not_served", std::to_string(f.now.not_served));
  }
  add_counters(d, f.now);
  if (!f.has_map) {
    d.level = dds::Diagnostic::Warn;
    d.message = fmt::format("no anchor map yet ({} tag updates without one)", f.now.no_map);
  } else if (updates > 0 && f.now.fixes == f.before.fixes) {
    d.level = dds::Diagnostic::Warn;
    d.message = fmt::format("{} tag updates in {:.0f} s but no fix (too few anchors: {}, unsolved: {})", updates,
                            period, f.now.too_few_anchors - f.before.too_few_anchors,
                            f.now.unsolved - f.before.unsolved);
  } else {
    d.message = fmt::format("{:.1f} fixes/s, {} tags, map {}", fix_rate, f.tags, f.now.calibration_id);
  }
  if (f.shards > 1)
    d.message += fmt::format(" (shard {} of {}, serving with shards {})", f.shard, f.shards,
                             dds::shard_list(f.shards_alive));
  return d;
}

}  // namespace uwb::localizer_node
