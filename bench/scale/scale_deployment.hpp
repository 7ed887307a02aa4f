// The deployment file of the scale benchmark: `anchors` on a square grid, `tags` PANS tag devices
// (pans-shell, streaming at `rate_hz`) scattered over the grid, and the sim: section that drives
// them. The anchors have no devices: their map is published by the benchmark itself.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace uwb::bench {

struct ScaleLayout {
  int anchors = 64;
  int tags = 1000;
  double rate_hz = 10.0;
  double spacing_m = 10.0;   // grid pitch of the anchors
  int max_anchors = 4;       // PANS ranges with its nearest 4 anchors
  uint64_t seed = 11;
  int domain_id = 97;
  int shards = 1;            // localizer.shards: uwb_localizer processes sharing the tags
  std::string port_dir;      // device port links are <port_dir>/tagNNNN
};

struct ScaleDeployment {
  std::string yaml;                          // the whole deployment file
  std::vector<uint16_t> anchor_ids;          // 1..anchors
  std::vector<Eigen::Vector3d> anchor_positions;
  std::vector<uint16_t> tag_ids;
  std::vector<std::string> tag_ports;        // devices[].port, in tag order
};

// Throws std::invalid_argument on a layout that cannot be built (too few anchors, rate out of
// PANS' range, more tags than short addresses).
ScaleDeployment make_scale_deployment(const ScaleLayout& layout);

}  // namespace uwb::bench
