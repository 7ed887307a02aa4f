// Speed of one tag fix (linear fix + Gauss-Newton + covariance + chi-square test), against Ceres.
//   bench_localizer --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <mutex>

#include "bench_data.hpp"
#include "ceres_reference_fix.hpp"
#include "uwb/localization/crlb.hpp"
#include "uwb/localization/localizer.hpp"
#include "uwb/localization/tag_pipeline.hpp"

namespace uwb::localization::bench {
namespace {

Options options_for(int dimensions) {
  Options o;
  o.dimensions = dimensions;
  o.tag_height = kTagHeight;
  return o;
}

template <int D, int N>
void BM_Fix(benchmark::State& state) {
  const auto sets = bench_sets(N, D);
  const Localizer localizer(options_for(D));
  std::size_t k = 0;
  int failed = 0;
  for (auto _ : state) {
    const Fix fix = localizer.solve(sets[k].ranges);
    failed += fix.ok ? 0 : 1;
    benchmark::DoNotOptimize(fix);
    k = (k + 1) % sets.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["failed"] = failed;
}

// The DDS participant's case: the calibrated map gives every anchor a covariance (3 cm here).
template <int D, int N>
void BM_FixWithAnchorCovariance(benchmark::State& state) {
  const auto sets = bench_sets(N, D, 0.0, 0.03);
  const Localizer localizer(options_for(D));
  std::size_t k = 0;
  int failed = 0;
  for (auto _ : state) {
    const Fix fix = localizer.solve(sets[k].ranges);
    failed += fix.ok ? 0 : 1;
    benchmark::DoNotOptimize(fix);
    k = (k + 1) % sets.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["failed"] = failed;
}

// One range per fix carries a +1.5 m NLOS error: chi-square fails, N leave-one-out solves.
template <int D, int N>
void BM_FixWithOutlier(benchmark::State& state) {
  const auto sets = bench_sets(N, D, 1.5);
  const Localizer localizer(options_for(D));
  std::size_t k = 0;
  int rejected = 0;
  for (auto _ : state) {
    const Fix fix = localizer.solve(sets[k].ranges);
    rejected += fix.rejected_index ? 1 : 0;
    benchmark::DoNotOptimize(fix);
    k = (k + 1) % sets.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["rejected"] = benchmark::Counter(rejected, benchmark::Counter::kAvgIterations);
}

template <int D, int N>
void BM_Crlb(benchmark::State& state) {
  const auto sets = bench_sets(N, D);
  const Options options = options_for(D);
  std::size_t k = 0;
  for (auto _ : state) {
    const Crlb bound = crlb(sets[k].tag, sets[k].ranges, options);
    benchmark::DoNotOptimize(bound);
    k = (k + 1) % sets.size();
  }
  state.SetItemsProcessed(state.iterations());
}

template <int D, int N>
void BM_CeresNaiveFix(benchmark::State& state) {
  const auto sets = bench_sets(N, D);
  std::size_t k = 0;
  for (auto _ : state) {
    const Eigen::Vector3d p = ceres_naive_fix<D>(sets[k].ranges, kTagHeight);
    benchmark::DoNotOptimize(p);
    k = (k + 1) % sets.size();
  }
  state.SetItemsProcessed(state.iterations());
}

template <int D, int N>
void BM_CeresTinySolverFix(benchmark::State& state) {
  const auto sets = bench_sets(N, D);
  std::size_t k = 0;
  for (auto _ : state) {
    const Eigen::Vector3d p = tiny_solver_fix<D, N>(sets[k].ranges, kTagHeight);
    benchmark::DoNotOptimize(p);
    k = (k + 1) % sets.size();
  }
  state.SetItemsProcessed(state.iterations());
}

// The localizer node's whole per-update work (TagPipeline: ranges against the map, stamp checks,
// tracked solve with the learnt offsets, learning from the fix), 16 tags in turn; Locked: under
// an uncontended mutex, as the node calls it (once for the update, once for the learning).
template <int D, int N, bool Locked>
void BM_TagPipelineUpdate(benchmark::State& state) {
  const auto sets = bench_sets(N, D);
  TagPipelineOptions o;
  o.solver = options_for(D);
  TagPipeline pipeline(o);
  AnchorMap map;
  map.calibration_id = 1;
  for (const AnchorRange& r : sets[0].ranges)
    map.anchors.push_back({r.anchor_id, r.anchor_position, Eigen::Matrix3d::Identity() * 1e-4, true, 0.0, 0.0});
  pipeline.take_map(map, false);
  std::vector<TagUpdate> updates(sets.size());
  for (std::size_t k = 0; k < sets.size(); ++k) {
    updates[k].tag = static_cast<std::uint16_t>(0x1A00 + k % 16);
    for (const AnchorRange& r : sets[k].ranges) updates[k].ranges.push_back({r.anchor_id, r.distance_m, r.stddev_m});
  }
  std::mutex mutex;
  UpdateResult result;
  double stamp = 1.7e9;
  std::size_t k = 0;
  int failed = 0;
  for (auto _ : state) {
    TagUpdate& u = updates[k];
    u.stamp_s = stamp += 0.001;
    if (Locked) {
      { std::lock_guard<std::mutex> lock(mutex); pipeline.update(u, stamp, result); }
      std::lock_guard<std::mutex> lock(mutex);
      pipeline.learn_from(u, result);
    } else {
      pipeline.update(u, stamp, result);
      pipeline.learn_from(u, result);
    }
    failed += result.fix.ok ? 0 : 1;
    benchmark::DoNotOptimize(result.fix);
    k = (k + 1) % updates.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["failed"] = failed;
}

BENCHMARK_TEMPLATE(BM_Fix, 2, 4);
BENCHMARK_TEMPLATE(BM_Fix, 2, 8);
BENCHMARK_TEMPLATE(BM_Fix, 2, 16);
BENCHMARK_TEMPLATE(BM_Fix, 3, 4);
BENCHMARK_TEMPLATE(BM_Fix, 3, 8);
BENCHMARK_TEMPLATE(BM_Fix, 3, 16);
BENCHMARK_TEMPLATE(BM_FixWithAnchorCovariance, 2, 4);
BENCHMARK_TEMPLATE(BM_FixWithAnchorCovariance, 3, 8);
BENCHMARK_TEMPLATE(BM_FixWithOutlier, 2, 8);
BENCHMARK_TEMPLATE(BM_FixWithOutlier, 3, 8);
BENCHMARK_TEMPLATE(BM_Crlb, 3, 8);
BENCHMARK_TEMPLATE(BM_CeresTinySolverFix, 2, 4);
BENCHMARK_TEMPLATE(BM_CeresTinySolverFix, 3, 8);
BENCHMARK_TEMPLATE(BM_CeresNaiveFix, 2, 4);
BENCHMARK_TEMPLATE(BM_CeresNaiveFix, 3, 8);
BENCHMARK_TEMPLATE(BM_TagPipelineUpdate, 2, 8, false);
BENCHMARK_TEMPLATE(BM_TagPipelineUpdate, 2, 8, true);
BENCHMARK_TEMPLATE(BM_TagPipelineUpdate, 3, 8, false);
BENCHMARK_TEMPLATE(BM_TagPipelineUpdate, 3, 8, true);

}  // namespace
}  // namespace uwb::localization::bench

BENCHMARK_MAIN();
