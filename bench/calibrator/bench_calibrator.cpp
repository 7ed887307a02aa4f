// Speed of one calibration from a cold start (no previous map) at sigma = 5 cm, 5 samples a
// direction, both directions of every pair, anchors on a grid / square over 20 m x 20 m.
// Reports the median of 5 repetitions.
#include "naive_ceres.hpp"
#include "range_simulation.hpp"
#include "uwb/calibration/calibrator.hpp"

#include <benchmark/benchmark.h>

#include <map>
#include <stdexcept>

namespace {

using namespace uwb::calibration;

struct Fixture {
  std::vector<AnchorSpec> anchors;
  std::vector<std::vector<PairRange>> rounds;  // several rounds, cycled, so no one input is special
  std::vector<AnchorPosition> previous;        // the map of round 0, for the mobile variant
};

const Fixture& fixture(int n) {
  static std::map<int, Fixture> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  Fixture f;
  f.anchors = sim::anchor_specs(static_cast<std::size_t>(n));
  const auto truth = sim::square_layout(n, 20.0);
  std::mt19937_64 rng(100 + static_cast<unsigned>(n));
  for (int r = 0; r < 8; ++r) f.rounds.push_back(sim::simulate_round(f.anchors, truth, sim::NoiseModel{}, rng).ranges);
  const Result first = calibrate(f.anchors, f.rounds[0]);
  if (!first.ok) throw std::runtime_error("benchmark fixture does not solve: " + first.reason);
  f.previous = first.positions();
  return cache.emplace(n, std::move(f)).first->second;
}

void BM_Robust(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  Calibrator calibrator;  // reused: its working memory persists between calls
  std::size_t k = 0;
  for (auto _ : state) {
    Result r = calibrator.calibrate(f.anchors, f.rounds[k++ % f.rounds.size()]);
    if (!r.ok) state.SkipWithError(r.reason.c_str());
    benchmark::DoNotOptimize(r);
  }
}

void BM_RobustWithPreviousMap(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  Calibrator calibrator;
  std::size_t k = 0;
  for (auto _ : state) {
    Result r = calibrator.calibrate(f.anchors, f.rounds[k++ % f.rounds.size()], &f.previous);
    if (!r.ok) state.SkipWithError(r.reason.c_str());
    benchmark::DoNotOptimize(r);
  }
}

// Rounds with NLOS (exactly 10 % of the pairs +0.3..3 m): the outlier path (consensus starts,
// escapes, ambiguity checks). A refusal is a valid outcome here, not an error.
const std::vector<std::vector<PairRange>>& nlos_rounds(int n) {
  static std::map<int, std::vector<std::vector<PairRange>>> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  const auto anchors = sim::anchor_specs(static_cast<std::size_t>(n));
  const auto truth = sim::square_layout(n, 20.0);
  sim::NoiseModel noise;
  noise.nlos_fraction = 0.10;
  noise.nlos_exact = true;
  std::mt19937_64 rng(300 + static_cast<unsigned>(n));
  std::vector<std::vector<PairRange>> rounds;
  for (int r = 0; r < 16; ++r) rounds.push_back(sim::simulate_round(anchors, truth, noise, rng).ranges);
  return cache.emplace(n, std::move(rounds)).first->second;
}

void BM_RobustNlos(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto anchors = sim::anchor_specs(static_cast<std::size_t>(n));
  const auto& rounds = nlos_rounds(n);
  Calibrator calibrator;
  std::size_t k = 0;
  for (auto _ : state) {
    Result r = calibrator.calibrate(anchors, rounds[k++ % rounds.size()]);
    benchmark::DoNotOptimize(r);
  }
}

void BM_Paper(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  Options o;
  o.method = Method::Paper;
  Calibrator calibrator(o);
  std::size_t k = 0;
  for (auto _ : state) {
    Result r = calibrator.calibrate(f.anchors, f.rounds[k++ % f.rounds.size()]);
    if (!r.ok) state.SkipWithError(r.reason.c_str());
    benchmark::DoNotOptimize(r);
  }
}

void BM_NaiveCeres(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  for (auto _ : state) {
    auto p = uwb::bench::naive_ceres_calibrate(f.anchors, f.rounds[k++ % f.rounds.size()]);
    benchmark::DoNotOptimize(p);
  }
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int n : {4, 8, 16, 36, 64}) b->Arg(n);
  b->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
}

BENCHMARK(BM_Robust)->Apply(sizes);
BENCHMARK(BM_RobustWithPreviousMap)->Apply(sizes);
BENCHMARK(BM_RobustNlos)->Arg(8)->Arg(16)->Arg(36)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Paper)->Apply(sizes);
BENCHMARK(BM_NaiveCeres)->Apply(sizes);

}  // namespace

BENCHMARK_MAIN();
