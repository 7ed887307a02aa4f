#include "uwb/launch/demo_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace uwb::launch {
namespace {

constexpr uint8_t kStart = 0;      // CalibrationCommand START
constexpr uint8_t kMeasuring = 1;  // CalibrationStatus MEASURING
constexpr uint8_t kFailed = 4;

MapResult analyse_map(const AnalysisSetup& setup, const GroundTruthLog& truth, const MonitorLog& log,
                      const SeenMap& m, double previous_map_time, double fallback_latency_s) {
  MapResult r;
  r.map = m;
  // The START this map answers: the last one with its request id before it, after the previous map.
  for (const auto& c : log.commands)
    if (c.command == kStart && c.request_id == m.request_id && c.stamp <= m.stamp && c.stamp > previous_map_time)
      r.start_time = c.stamp;
  if (!r.start_time)
    for (const auto& s : log.statuses)
      if (s.state == kMeasuring && s.request_id == m.request_id && s.stamp <= m.stamp && s.stamp > previous_map_time)
        r.start_time = s.stamp;
  // A START sent before the monitor had joined is not seen: the map's stamp less the typical latency.
  r.truth_time = r.start_time.value_or(m.stamp - fallback_latency_s);
  if (r.start_time) r.latency_s = m.stamp - *r.start_time;
  const auto frame = truth_frame(setup, truth, r.truth_time);
  if (!frame) return r;
  for (const auto& a : m.anchors) {
    const auto t = truth.at(EntityKind::Anchor, a.id, r.truth_time);
    if (!t) continue;
    AnchorError e;
    e.id = a.id;
    e.estimate = a.position;
    e.sigma = a.sigma;
    e.truth_map = setup.fixed_frame ? *t : frame->to_map(*t);
    e.error = position_error(e.estimate, e.truth_map, setup.dimensions);
    e.counted = setup.fixed_frame || setup.anchor_ids.empty() || a.id != setup.anchor_ids.front();
    r.anchors.push_back(e);
  }
  return r;
}

// Errors of `m` against the anchors' truth at `time`.
std::vector<double> map_errors_at(const AnalysisSetup& setup, const GroundTruthLog& truth, const SeenMap& m,
                                  double time) {
  std::vector<double> out;
  const auto frame = truth_frame(setup, truth, time);
  if (!frame) return out;
  for (const auto& a : m.anchors) {
    if (!setup.fixed_frame && !setup.anchor_ids.empty() && a.id == setup.anchor_ids.front()) continue;
    const auto t = truth.at(EntityKind::Anchor, a.id, time);
    if (!t) continue;
    out.push_back(position_error(a.position, setup.fixed_frame ? *t : frame->to_map(*t), setup.dimensions));
  }
  return out;
}

}  // namespace

Stats stats_of(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0, sq = 0;
  for (double x : v) {
    sum += x;
    sq += x * x;
  }
  s.mean = sum / static_cast<double>(v.size());
  s.rms = std::sqrt(sq / static_cast<double>(v.size()));
  s.max = v.back();
  // Nearest rank.
  const size_t rank = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(v.size())));
  s.p95 = v[std::max<size_t>(rank, 1) - 1];
  return s;
}

std::optional<GaugeFrame> truth_frame(const AnalysisSetup& setup, const GroundTruthLog& truth, double time) {
  if (setup.fixed_frame) return GaugeFrame{};
  std::vector<Eigen::Vector3d> anchors;
  for (size_t i = 0; i < setup.anchor_ids.size() && i < 4; ++i) {
    const auto p = truth.at(EntityKind::Anchor, setup.anchor_ids[i], time);
    if (!p) break;
    anchors.push_back(*p);
  }
  return gauge_frame(anchors, setup.dimensions);
}

Analysis analyse(const AnalysisSetup& setup, const GroundTruthLog& truth, const MonitorLog& log) {
  Analysis out;
  // Maps, in calibration order, each once (a late-joining reader may see the latched one again).
  std::vector<SeenMap> maps;
  for (const auto& m : log.maps)
    if (maps.empty() || m.calibration_id > maps.back().calibration_id) maps.push_back(m);
  double previous = 0;
  std::vector<double> latencies;
  for (const auto& m : maps) {
    const MapResult r = analyse_map(setup, truth, log, m, previous, 0.0);
    if (r.latency_s) latencies.push_back(*r.latency_s);
    previous = m.stamp;
  }
  std::sort(latencies.begin(), latencies.end());
  const double typical_latency = latencies.empty() ? 0.0 : latencies[latencies.size() / 2];
  previous = 0;
  for (const auto& m : maps) {
    out.maps.push_back(analyse_map(setup, truth, log, m, previous, typical_latency));
    previous = m.stamp;
  }
  for (const auto& s : log.statuses)
    if (s.state == kFailed) ++out.failed_calibrations;

  // Fixes.
  std::map<uint32_t, std::vector<double>> tag_errors_by_map;
  std::vector<double> all_tags;
  for (const auto& f : log.fixes) {
    const auto frame = truth_frame(setup, truth, f.stamp);
    const auto t = truth.at(EntityKind::Tag, f.tag, f.stamp);
    if (!frame || !t) continue;
    FixResult r;
    r.fix = f;
    r.truth_map = frame->to_map(*t);
    r.estimate_world = frame->to_world(f.position);
    r.error = position_error(f.position, r.truth_map, setup.tag_dimensions);
    tag_errors_by_map[f.calibration_id].push_back(r.error);
    all_tags.push_back(r.error);
    out.fixes.push_back(r);
  }
  out.tags_all = stats_of(all_tags);
  if (log.fixes.size() >= 2) {
    double first = log.fixes.front().received, last = first;
    for (const auto& f : log.fixes) {
      first = std::min(first, f.received);
      last = std::max(last, f.received);
    }
    if (last > first) out.fixes_per_second = static_cast<double>(log.fixes.size() - 1) / (last - first);
  }

  // Anchor drift: the map in use (the last one stamped before) at every ground-truth step.
  for (const auto& [time, step] : truth.steps()) {
    const SeenMap* in_use = nullptr;
    for (const auto& m : maps)
      if (m.stamp <= time) in_use = &m;
    if (in_use == nullptr) continue;
    const auto frame = truth_frame(setup, truth, time);
    if (!frame) continue;
    for (const auto& a : in_use->anchors) {
      const auto t = truth.at(EntityKind::Anchor, a.id, time);
      if (!t) continue;
      out.drift.push_back({time, step, in_use->calibration_id, a.id,
                           position_error(a.position, setup.fixed_frame ? *t : frame->to_map(*t), setup.dimensions)});
    }
  }

  // Per calibration: before (the previous map) and after (this one).
  std::vector<double> all_anchors;
  for (size_t k = 0; k < out.maps.size(); ++k) {
    const MapResult& m = out.maps[k];
    CalibrationRow row;
    row.index = k + 1;
    row.calibration_id = m.map.calibration_id;
    row.request_id = m.map.request_id;
    row.start_time = m.start_time;
    row.latency_s = m.latency_s;
    row.map_time = m.map.stamp;
    std::vector<double> after;
    for (const auto& a : m.anchors)
      if (a.counted) after.push_back(a.error);
    all_anchors.insert(all_anchors.end(), after.begin(), after.end());
    row.anchor_after = stats_of(after);
    if (k > 0) {
      row.anchor_before = stats_of(map_errors_at(setup, truth, out.maps[k - 1].map, m.truth_time));
      row.tag_before = stats_of(tag_errors_by_map[out.maps[k - 1].map.calibration_id]);
    }
    row.tag_after = stats_of(tag_errors_by_map[m.map.calibration_id]);
    out.calibrations.push_back(row);
  }
  out.anchors_all = stats_of(all_anchors);
  return out;
}

}  // namespace uwb::launch
