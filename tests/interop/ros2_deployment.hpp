// The real uwb_calibrator and uwb_localizer of build/bin, started as a ROS 2 user on one host would
// run them next to ROS 2 nodes: one deployment file, ROS_DOMAIN_ID, and ROS_LOCALHOST_ONLY=1 (so
// that they advertise 127.0.0.1, which the loopback-only Cyclone participant reaches).
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "process.hpp"

namespace uwb::interop {

// Anchors with ids 1..N in calibration order (the first is the origin, the second on +x), planar
// (calibrator and localizer in 2-D, every anchor and tag at height 0), START rounds time out
// after `round_timeout_s`, no periodic recalibration.
std::string planar_deployment_yaml(int domain_id, const std::string& network, size_t anchors,
                                   double round_timeout_s);

class Ros2Deployment {
 public:
  struct Processes {
    bool calibrator = true;
    bool localizer = true;
  };
  // Writes the deployment file into a temporary folder and starts the processes; their output goes
  // to log files there (output() shows it in failure messages).
  Ros2Deployment(int domain_id, const std::string& deployment_yaml, Processes processes);
  ~Ros2Deployment();
  Ros2Deployment(const Ros2Deployment&) = delete;
  Ros2Deployment& operator=(const Ros2Deployment&) = delete;

  int process_count() const;
  // Waits until every process has its participant and node up (its "running on domain" line), so a
  // participant created after this finds them at its first discovery announcement.
  bool wait_until_running(std::chrono::milliseconds timeout);
  // Every process still running.
  bool running();
  // Every process's output so far, each under its name.
  std::string output() const;
  // SIGTERM to each; true when all exited with status 0.
  bool stop();

 private:
  test::TempDir dir_;
  std::vector<std::pair<std::string, std::unique_ptr<test::Process>>> processes_;
};

}  // namespace uwb::interop
