#include "bench_deployment.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "range_simulation.hpp"

namespace uwb::bench {

namespace {
constexpr double kPairTimeoutS = 0.065;          // uwb_sim's sim.tiers defaults
constexpr double kMeasurementIntervalS = 0.0035;
}  // namespace

std::vector<Eigen::Vector3d> bench_layout(int anchors, double side) {
  if (anchors < 3) throw std::invalid_argument(fmt::format("{} anchors: a calibration needs at least 3", anchors));
  return calibration::sim::square_layout(anchors, side);
}

std::string deployment_yaml(const BenchDeployment& d) {
  std::string s = fmt::format("domain_id: {}\nnetwork: bench\nanchors:\n", d.domain_id);
  for (std::size_t i = 0; i < d.truth.size(); ++i) s += fmt::format("  - {{id: {}}}\n", i + 1);
  s += fmt::format("calibrator:\n  dimensions: 2\n  period_s: 0\n  measurements_per_pair: {}\n  round_timeout_s: {}\n",
                   d.measurements_per_pair, d.round_timeout_s);
  if (d.tiers_port.empty()) return s;
  s += fmt::format("devices:\n  - {{port: {}, protocol: tiers-autocal, role: anchor, id: 1}}\n", d.tiers_port);
  s += "sim:\n  seed: 11\n  step_s: 0.5\n  steps: 0\n  anchors:\n";
  for (std::size_t i = 0; i < d.truth.size(); ++i)
    s += fmt::format("    - {{id: {}, position: [{}, {}, {}], motion: static}}\n", i + 1, d.truth[i].x(), d.truth[i].y(),
                     d.truth[i].z());
  s += "  ranging:\n    anchors: {sigma: 0.04, quantum: 0.01}\n";
  s += fmt::format("  tiers: {{measurements_per_pair: {}, pair_timeout_s: {}, measurement_interval_s: {}}}\n",
                   d.measurements_per_pair, kPairTimeoutS, kMeasurementIntervalS);
  return s;
}

double tiers_round_model_s(int anchors, int measurements_per_pair) {
  const double n = anchors;
  return n * (n - 1) * (kPairTimeoutS + measurements_per_pair * kMeasurementIntervalS);
}

}  // namespace uwb::bench
