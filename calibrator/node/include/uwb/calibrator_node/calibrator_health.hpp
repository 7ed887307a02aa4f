// What the calibrator says on /diagnostics once a second: WARN while it has no map, when its last
// request failed (with the reason) or when the map has grown old for its period; OK with the map's
// id and residual otherwise. The values: the map's age, residual and range offsets, the counters,
// and what the last refinement or trial did (why a refined map was held back).
#pragma once

#include <optional>
#include <string>

#include "uwb/calibrator_node/coordinator.hpp"
#include "uwb/calibrator_node/map_keeper.hpp"
#include "uwb/calibrator_node/state_file.hpp"
#include "uwb/dds/diagnostics.hpp"

namespace uwb::calibrator_node {

struct CalibratorFacts {
  std::string network;
  std::string phase;               // "idle", "measuring", "solving"
  Stats stats;
  std::optional<StoredMap> map;    // the last map published
  double now_s = 0.0;              // wall clock, seconds since the epoch (the map's stamp_s is too)
  std::string last_failure;        // the reason of the last FAILED; empty after a DONE
  double period_s = 0.0;           // calibrator.period_s
  KeeperStats keeper;              // the map's refinement from the tags' ranges and its trials
};

dds::Diagnostic calibrator_health(const CalibratorFacts& facts);

}  // namespace uwb::calibrator_node
