// The calibrator's state file: the last anchor map with its joint covariance, kept across restarts
// (calibrator.state_file).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "uwb/calibration/types.hpp"

namespace uwb::calibrator_node {

struct StoredMap {
  uint32_t calibration_id = 0;
  uint32_t request_id = 0;
  double residual_rms = 0.0;
  double stamp_s = 0.0;  // seconds since the epoch
  std::vector<calibration::AnchorEstimate> anchors;
  // The joint covariance of positions and offsets (calibration::Result::joint_covariance's layout:
  // 3 position coordinates per anchor, then one offset per anchor), or empty when the map has none.
  Eigen::MatrixXd joint;
};

// Writes atomically (a temporary file renamed over the old one). Throws std::runtime_error.
void save_state(const std::string& path, const StoredMap& map);
// nullopt when the file does not exist; throws std::runtime_error("<path>: <problem>") when it is
// unreadable or malformed.
std::optional<StoredMap> load_state(const std::string& path);

}  // namespace uwb::calibrator_node
