// What uwb_sim runs: the deployment file plus its `sim:` section (documented in sim/README.md and
// deploy/demo.yaml), validated into a world and emulator settings.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <uwb/config/deployment.hpp>

#include "uwb/sim/fault.hpp"
#include "uwb/sim/pans_device.hpp"
#include "uwb/sim/tiers_device.hpp"
#include "uwb/sim/world.hpp"

namespace uwb::sim {

struct Scenario {
  config::Deployment deployment;
  WorldConfig world;              // anchors in deployment order; tags from sim.tags
  uint64_t steps = 0;             // stop after this many world steps (0 = no limit)
  double duration_s = 0.0;        // stop after this long (0 = no limit)
  std::filesystem::path ground_truth;  // CSV path, empty = none
  TiersTiming tiers;
  PansSettings pans;
  std::vector<Fault> faults;      // sorted by at_s; ports resolved like devices[].port
};

// Loads the deployment file and its sim: section. Throws config::ConfigError with one line
// "<file>: <key>: <problem>".
Scenario load_scenario(const std::filesystem::path& file);

// The same from an already loaded deployment (its root holds the sim: section).
Scenario scenario_from_deployment(config::Deployment deployment);

}  // namespace uwb::sim
