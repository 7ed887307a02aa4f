// Cost of the calibrator's refinement from tag traffic: 3 tags at 10 Hz ranging to 8 anchors,
// moving at ~0.5 m/s; one iteration is one refine_period_s (5 s) of traffic: 150 updates added
// (each fixed on the map and tested for motion, and each judging the candidate on trial as the
// calibrator's MapKeeper does), then one refine() and the trial of its map. The counter
// core_percent is the share of one core that this costs in real time (CPU time over the 5 s of
// traffic).
#include "uwb/calibration/map_refiner.hpp"
#include "uwb/calibration/map_trial.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace uwb::calibration;

constexpr double kWindowS = 5.0;
constexpr int kAnchors = 8;

std::vector<Eigen::Vector3d> anchor_truth() {
  std::vector<Eigen::Vector3d> a;
  for (int i = 0; i < kAnchors; ++i) {
    const double t = 2.0 * M_PI * i / kAnchors;
    a.emplace_back(4.0 * std::cos(t), 3.5 * std::sin(t), 1.0);
  }
  return a;
}

std::vector<TagUpdate> window_of_traffic(const std::vector<Eigen::Vector3d>& anchors, int window, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<TagUpdate> out;
  for (int k = 0; k < 50; ++k) {
    const double s = 0.1 * (50 * window + k);
    for (int t = 0; t < 3; ++t) {
      const Eigen::Vector3d x(2.5 * std::sin(0.2 * s + 2.0 * t), 2.0 * std::cos(0.17 * s + t), 0.97);
      TagUpdate u{static_cast<std::uint16_t>(100 + t), s, {}};
      for (int a = 0; a < kAnchors; ++a)
        u.ranges.push_back({static_cast<std::uint16_t>(a + 1), (x - anchors[a]).norm() + 0.15 + noise(rng), 0.05});
      out.push_back(u);
    }
  }
  return out;
}

void BM_RefineFromTags(benchmark::State& state) {
  const auto truth = anchor_truth();
  std::mt19937 rng(3);
  std::vector<AnchorEstimate> map;
  std::normal_distribution<double> tape(0.0, 0.15);
  for (int i = 0; i < kAnchors; ++i) {
    AnchorEstimate a;
    a.id = static_cast<std::uint16_t>(i + 1);
    a.position = truth[i] + Eigen::Vector3d(tape(rng), tape(rng), 0.0);
    a.covariance = 0.09 * Eigen::Matrix3d::Identity();
    map.push_back(a);
  }
  std::vector<std::vector<TagUpdate>> windows;
  for (int w = 0; w < 20; ++w) windows.push_back(window_of_traffic(truth, w, rng));
  RefinerOptions options;  // as a 2-D localizer's deployment gives it: tags at 0.97 m
  options.tag_dimensions = 2;
  options.tag_height_m = 0.97;
  MapRefiner refiner(options);
  MapTrial trial(tag_fix_options(options));
  refiner.reset(map, 0.0);
  std::size_t counted = 0;
  std::size_t w = 0;
  double cpu_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const TagUpdate& u : windows[w % windows.size()]) {
      counted += refiner.add(u) ? 1 : 0;
      benchmark::DoNotOptimize(trial.add(u));
    }
    benchmark::DoNotOptimize(refiner.refine(kWindowS * static_cast<double>(w + 1)));
    trial.propose(refiner.map(), map);
    cpu_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (++w % windows.size() == 0) refiner.reset(map, 0.0);
  }
  state.counters["core_percent"] = 100.0 * cpu_s / (kWindowS * static_cast<double>(state.iterations()));
  state.counters["counted_per_window"] = static_cast<double>(counted) / static_cast<double>(state.iterations());
}

}  // namespace

BENCHMARK(BM_RefineFromTags)->Unit(benchmark::kMillisecond);
