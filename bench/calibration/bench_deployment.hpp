// The deployments bench_calibration runs the real processes with: N anchors on a square / grid
// (tests/calibrator/range_simulation.hpp's square_layout), 2-D, calibration only on command.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace uwb::bench {

struct BenchDeployment {
  int domain_id = 0;
  std::vector<Eigen::Vector3d> truth;  // anchor i has id i + 1
  double round_timeout_s = 10.0;       // calibrator.round_timeout_s
  // With `tiers_port` set: a tiers-autocal device (the origin anchor's) on that port, and the
  // sim: section that uwb_sim emulates it from (static anchors at `truth`, DWM1001-like noise).
  std::string tiers_port;
  int measurements_per_pair = 5;
};

// Anchor positions: the 4 corners, or a k x k grid, over `side` metres.
std::vector<Eigen::Vector3d> bench_layout(int anchors, double side);

// The deployment file's text (network "bench").
std::string deployment_yaml(const BenchDeployment& d);

// The emulated TIERS firmware's round time: N(N-1) pairs x (pair_timeout_s + M x interval), with
// uwb_sim's defaults (65 ms, 3.5 ms).
double tiers_round_model_s(int anchors, int measurements_per_pair);

}  // namespace uwb::bench
