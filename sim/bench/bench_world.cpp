// What the simulated world costs: the offline study replays 20 runs x 1000 steps of the paper's
// set-up (4 anchors on robots, 3 tags), with a round every 10 steps and every tag ranged per step.
#include <benchmark/benchmark.h>

#include "uwb/sim/world.hpp"

namespace {

using namespace uwb::sim;

WorldConfig paper(uint64_t seed, int anchors) {
  WorldConfig c;
  c.seed = seed;
  c.step_s = 0.5;
  c.area.min = Eigen::Vector3d(-50, -50, 0);
  c.area.max = Eigen::Vector3d(50, 50, 2);
  for (int i = 0; i < anchors; ++i) {
    EntityConfig a;
    a.id = static_cast<uint16_t>(i + 1);
    a.position = Eigen::Vector3d(8.0 * (i % 2), 6.0 * ((i / 2) % 2) + 0.5 * (i / 4), 0.3);
    a.motion.kind = MotionKind::Paper;
    a.motion.velocity = Eigen::Vector3d(0.08, 0.02 * (i % 3), 0);
    a.motion.noise = 0.03;
    c.anchors.push_back(a);
  }
  for (int t = 0; t < 3; ++t) {
    EntityConfig e;
    e.id = static_cast<uint16_t>(0x1A01 + t);
    e.position = Eigen::Vector3d(0, 0, 1.0);
    e.motion.kind = MotionKind::InHull;
    e.motion.weights.assign(static_cast<std::size_t>(anchors), 1.0);
    e.motion.weights[static_cast<std::size_t>(t % anchors)] = 3.0;
    e.motion.noise = 0.01;
    c.tags.push_back(e);
  }
  c.anchor_ranging.nlos_probability = 0.02;
  c.anchor_ranging.dropout_probability = 0.01;
  c.tag_ranging.nlos_probability = 0.02;
  return c;
}

void BM_Step(benchmark::State& state) {
  World w(paper(1, 4));
  for (auto _ : state) {
    w.step();
    benchmark::DoNotOptimize(w.tag_position(0));
  }
}
BENCHMARK(BM_Step);

void BM_AnchorRound(benchmark::State& state) {
  World w(paper(1, static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(w.anchor_round(5));
  state.SetLabel(std::to_string(state.range(0)) + " anchors, 5 per pair");
}
BENCHMARK(BM_AnchorRound)->Arg(4)->Arg(10)->Arg(20);

void BM_TagRanges(benchmark::State& state) {
  World w(paper(1, 4));
  for (auto _ : state) benchmark::DoNotOptimize(w.tag_ranges(0));
}
BENCHMARK(BM_TagRanges);

// One run of the paper's experiment as the study replays it (world side only).
void BM_PaperRun1000Steps(benchmark::State& state) {
  uint64_t seed = 1;
  for (auto _ : state) {
    World w(paper(seed++, 4));
    for (int s = 0; s < 1000; ++s) {
      w.step();
      if (s % 10 == 0) benchmark::DoNotOptimize(w.anchor_round(5));
      for (std::size_t t = 0; t < w.tag_count(); ++t) benchmark::DoNotOptimize(w.tag_ranges(t));
    }
  }
  state.SetLabel("x20 for the study");
}
BENCHMARK(BM_PaperRun1000Steps)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
