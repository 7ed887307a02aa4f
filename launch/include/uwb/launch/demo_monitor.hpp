// The demo monitor: a DDS participant inside uwb_launch that records every anchor map, tag fix,
// calibration status and command it sees, with the time it saw them. Thread-safe: the readers'
// threads add, snapshot() copies.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "uwb/config/deployment.hpp"

namespace uwb::launch {

struct SeenAnchor {
  uint16_t id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();  // sqrt of the covariance diagonal
};
struct SeenMap {
  double received = 0, stamp = 0;  // Unix seconds
  uint32_t calibration_id = 0, request_id = 0;
  float residual_rms = 0;
  std::vector<SeenAnchor> anchors;
};
struct SeenFix {
  double received = 0, stamp = 0;  // stamp = time of the ranges
  uint16_t tag = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  uint32_t calibration_id = 0;
  uint8_t anchors_used = 0;
  float residual_rms = 0;
};
struct SeenStatus {
  double received = 0, stamp = 0;
  uint32_t request_id = 0;
  uint8_t state = 0;  // CalibrationStatus IDLE..FAILED
  float progress = 0;
  std::string message;
};
struct SeenCommand {
  double received = 0, stamp = 0;
  uint8_t command = 0;  // START / ABORT
  uint32_t request_id = 0;
};

struct MonitorLog {
  std::vector<SeenMap> maps;
  std::vector<SeenFix> fixes;
  std::vector<SeenStatus> statuses;
  std::vector<SeenCommand> commands;
};


class DemoMonitor {
 public:
  // Joins the deployment's domain as participant "uwb_launch". Throws std::runtime_error.
  explicit DemoMonitor(const config::Deployment& deployment);
  ~DemoMonitor();
  DemoMonitor(const DemoMonitor&) = delete;
  DemoMonitor& operator=(const DemoMonitor&) = delete;

  MonitorLog snapshot() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uwb::launch
