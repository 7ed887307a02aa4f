#include "uwb/launch/progress_view.hpp"

#include "uwb/dds/status_text.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace uwb::launch {

std::string progress_line(const AnalysisSetup& setup, const GroundTruthLog& truth, const MonitorLog& log,
                          const ProgressFacts& facts) {
  std::string line = facts.steps_planned ? fmt::format("step {}/{}", facts.steps_done, facts.steps_planned)
                                         : fmt::format("step {}", facts.steps_done);
  if (!log.statuses.empty()) {
    const auto& s = log.statuses.back();
    line += fmt::format(" | calibration {:<9} {}", dds::calibration_state_name(s.state),
                        dds::progress_bar_percent(s.progress, 10));
  } else {
    line += " | calibration: no status yet";
  }
  // The newest map against the truth at its round, and the last fixes.
  MonitorLog recent;
  recent.commands = log.commands;
  recent.statuses = log.statuses;
  if (!log.maps.empty()) recent.maps.push_back(log.maps.back());
  const size_t tail = std::min<size_t>(log.fixes.size(), 30);
  recent.fixes.assign(log.fixes.end() - static_cast<long>(tail), log.fixes.end());
  const Analysis a = analyse(setup, truth, recent);
  if (!a.maps.empty())
    line += fmt::format(" | map {} anchors {:.3f} m", a.maps.back().map.calibration_id, a.anchors_all.mean);
  else
    line += " | no map yet";
  if (a.tags_all.n) line += fmt::format(" | tags {:.3f} m", a.tags_all.mean);
  line += fmt::format(" | fixes {} | restarts {}", log.fixes.size(), facts.restarts);
  return line;
}

}  // namespace uwb::launch
