// Speed of one tag fix (linear fix + Gauss-Newton + covariance + chi-square test), against Ceres.
//   bench_localizer --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "bench_data.hpp"
#include "ceres_reference_fix.hpp"
#include "uwb/localization/crlb.hpp"
#include "uwb/localization/localizer.hpp"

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

}  // namespace
}  // namespace uwb::localization::bench

BENCHMARK_MAIN();
