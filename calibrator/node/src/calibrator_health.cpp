#include "uwb/calibrator_node/calibrator_health.hpp"

#include <fmt/format.h>

namespace uwb::calibrator_node {
namespace {

std::string offsets_of(const StoredMap& map) {
  std::string out;
  for (const auto& a : map.anchors) out += fmt::format("{}{} {:+.3f}", out.empty() ? "" : ", ", a.id, a.range_offset);
  return out;
}

void add_counters(dds::Diagnostic& d, const Stats& s) {
  d.add("rounds", std::to_string(s.rounds));
  d.add("maps", std::to_string(s.maps));
  d.add("failures", std::to_string(s.failures));
  d.add("timeouts", std::to_string(s.timeouts));
  d.add("stale_rounds", std::to_string(s.stale_rounds));
  d.add("ranges_dropped", std::to_string(s.ranges_dropped));
  d.add("repeated_starts", std::to_string(s.repeated_starts));
}

}  // namespace

dds::Diagnostic calibrator_health(const CalibratorFacts& f) {
  dds::Diagnostic d;
  d.name = "uwb_calibrator: " + f.network;
  d.hardware_id = f.network;
  d.add("phase", f.phase);
  d.add("last_failure", f.last_failure.empty() ? "none" : f.last_failure);
  const double age = f.map ? f.now_s - f.map->stamp_s : 0.0;
  if (f.map) {
    d.add("calibration_id", std::to_string(f.map->calibration_id));
    d.add("map_age_s", fmt::format("{:.1f}", age));
    d.add("residual_rms_m", fmt::format("{:.4f}", f.map->residual_rms));
    d.add("range_offsets_m", offsets_of(*f.map));
  }
  add_counters(d, f.stats);
  d.add("tag_updates", std::to_string(f.keeper.tag_updates));
  d.add("tag_updates_counted", std::to_string(f.keeper.counted));
  d.add("refined_maps", std::to_string(f.keeper.refined_maps));
  d.add("refined_maps_held_back", std::to_string(f.keeper.held_back));
  d.add("last_refinement", f.keeper.last.empty() ? "none" : f.keeper.last);
  if (!f.last_failure.empty()) {
    d.level = dds::Diagnostic::Warn;
    d.message = "last request failed: " + f.last_failure;
  } else if (!f.map) {
    d.level = dds::Diagnostic::Warn;
    d.message = "no anchor map yet";
  } else if (f.period_s > 0 && age > 3 * f.period_s) {
    d.level = dds::Diagnostic::Warn;
    d.message = fmt::format("map {} is {:.0f} s old (period {:g} s)", f.map->calibration_id, age, f.period_s);
  } else {
    d.message = fmt::format("map {}, residual {:.3f} m", f.map->calibration_id, f.map->residual_rms);
  }
  return d;
}

}  // namespace uwb::calibrator_node
