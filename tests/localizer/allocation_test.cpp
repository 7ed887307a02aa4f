// The hot path must not touch the heap: global operator new is counted around solve() calls on
// every path (2-D, 3-D, outlier search, mirror test, refusals). Own executable, since it replaces
// the global allocation functions.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "scenarios.hpp"
#include "uwb/localization/localizer.hpp"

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

}  // namespace
}  // namespace uwb::localization
