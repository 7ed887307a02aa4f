// What uwb_launch starts: the `launch:` section of a deployment file, or the default plan
// (uwb_sim if `sim:` is present, one uwb_bridge per anchor device plus one for the tag devices,
// uwb_calibrator, uwb_localizer). See launch/README.md for the section's keys.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "uwb/config/deployment.hpp"

namespace uwb::launch {

enum class RestartPolicy { Never, OnFailure, Always };
const char* to_string(RestartPolicy p);

struct ProcessSpec {
  std::string name;                 // unique, shown on the terminal and used for the log file
  std::string executable;           // resolved absolute path
  std::vector<std::string> args;    // without argv[0]; includes --config FILE unless pass_config: false
  RestartPolicy restart = RestartPolicy::OnFailure;
  int max_restarts = 10;            // then the supervisor gives up on it
  bool ends_launch = false;         // its exit ends the launch (the simulation)
  bool wait_for_ports = false;      // started once every device port of devices: exists
  std::chrono::milliseconds max_backoff{8000};  // restart backoff: 0.5 s doubling up to this
};

struct LaunchPlan {
  std::vector<ProcessSpec> processes;  // in start order
  std::chrono::milliseconds grace{5000};       // SIGTERM -> SIGKILL
  std::chrono::milliseconds port_timeout{15000};  // waiting for the device ports
  // Between the first starts of two processes (launch.start_spacing_s). Default 0, and 0.5 s with
  // DDS Security: eight participants authenticating at once left a pair never matched in 1 of 4
  // secure demos (Fast DDS 2.9 gives up a handshake whose requests all came before the peer had
  // discovered it, and logs nothing).
  std::chrono::milliseconds start_spacing{0};
  std::vector<std::string> ports;      // devices[].port
  int domain_id = 0;                   // ROS_DOMAIN_ID given to every child
};

// Builds the plan; `bin_dir` is where executable names (no '/') are looked up first, then PATH.
// Throws config::ConfigError("<file>: launch...: <problem>") on a bad section or a missing executable.
LaunchPlan make_launch_plan(const config::Deployment& deployment, const std::string& bin_dir);

// Absolute path of `name` (bin_dir first, then PATH), or empty when nowhere executable.
std::string resolve_executable(const std::string& name, const std::string& bin_dir);

}  // namespace uwb::launch
