// The hot path must not touch the heap: global operator new is counted around solve() calls on
// every path (2-D, 3-D, outlier search, mirror test, refusals). Own executable, since it replaces
// the global allocation functions.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "scenarios.hpp"
#include "uwb/localization/localizer.hpp"
#include "uwb/localization/tag_pipeline.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// GCC 12 at -O1 with -fsanitize=address (make test-sanitize) inlines the replacement delete into
// gtest's `new TestClass` site and flags malloc/free under new/delete as mismatched: both are ours.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace uwb::localization {
namespace {

long allocations_during(const Localizer& localizer, const std::vector<AnchorRange>& ranges,
                        Fix& fix) {
  const long before = g_allocations.load();
  fix = localizer.solve(ranges);
  return g_allocations.load() - before;
}

TEST(Allocation, NoHeapOnAnyPath) {
  for (int dims : {2, 3}) {
    Options o;
    o.dimensions = dims;
    o.tag_height = 1.0;
    const Localizer localizer(o);
    const Eigen::Vector3d tag(3, 4, dims == 3 ? 1.5 : 1.0);
    auto clean = test::exact_ranges(test::anchor_layout(16, dims), tag, 0.05);
    clean[3].distance_m += 0.02;
    auto outlier = clean;
    outlier[5].distance_m += 2.0;
    auto coplanar = clean;
    for (std::size_t i = 0; i < coplanar.size(); ++i) {
      coplanar[i].anchor_position.z() = 2.5 + 0.002 * static_cast<double>(i % 3);
    }
    auto few = clean;
    few.resize(2);
    Fix fix;
    EXPECT_EQ(allocations_during(localizer, clean, fix), 0);
    EXPECT_TRUE(fix.ok);
    EXPECT_EQ(allocations_during(localizer, outlier, fix), 0);
    EXPECT_TRUE(fix.ok && fix.rejected_index == 5u);
    EXPECT_EQ(allocations_during(localizer, coplanar, fix), 0);
    EXPECT_EQ(allocations_during(localizer, few, fix), 0);
    EXPECT_FALSE(fix.ok);
  }
}

// The localizer's per-update path (ranges collected against the map, the stamp checks, the tracked
// solve) once the tag has been seen, and learning from the fix with the tag offset tracker; a
// standing tag, as most are between two of their moves. Not with the anchor offset learner: it
// solves for its offsets (on the heap) once per refresh_period_s and keeps a few small buffers
// per fix it learns from.
TEST(Allocation, NoHeapPerTagUpdate) {
  TagPipelineOptions o;
  o.learn_anchor_offsets = false;
  o.solver.dimensions = 2;
  o.solver.tag_height = 1.0;
  TagPipeline pipeline(o);
  AnchorMap map;
  map.calibration_id = 1;
  const auto anchors = test::anchor_layout(8, 2);
  for (std::size_t i = 0; i < anchors.size(); ++i)
    map.anchors.push_back({static_cast<std::uint16_t>(i + 1), anchors[i], Eigen::Matrix3d::Identity() * 1e-4, i == 0,
                           0.0, 0.0});
  pipeline.take_map(map, false);
  const Eigen::Vector3d tag(3, 4, 1.0);
  TagUpdate update;
  update.tag = 0x1A01;
  UpdateResult result;
  long update_allocations = 0, learn_allocations = 0;
  for (int k = 0; k < 200; ++k) {
    update.stamp_s = 1.7e9 + 0.1 * k;
    update.ranges.clear();
    for (const auto& a : map.anchors)
      update.ranges.push_back({a.id, (tag - a.position).norm() + 0.001 * ((k + a.id) % 3), 0.05});
    const long before = g_allocations.load();
    pipeline.update(update, update.stamp_s, result);
    const long solved = g_allocations.load();
    pipeline.learn_from(update, result);
    if (k >= 100) {  // past the first updates: the tag, its segment and the buffers exist
      update_allocations += solved - before;
      learn_allocations += g_allocations.load() - solved;
    }
    ASSERT_EQ(result.outcome, UpdateResult::Outcome::kFixed);
  }
  EXPECT_EQ(update_allocations, 0);
  EXPECT_EQ(learn_allocations, 0);
}

}  // namespace
}  // namespace uwb::localization
