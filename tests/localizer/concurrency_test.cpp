// One Localizer shared by several threads (as the DDS participant's listener threads do) gives
// exactly the fixes it gives sequentially.
#include <gtest/gtest.h>

#include <thread>

#include "scenarios.hpp"
#include "uwb/localization/localizer.hpp"

namespace uwb::localization {
namespace {

TEST(Concurrency, SharedLocalizerGivesTheSequentialFixes) {
  Options o;
  o.dimensions = 3;
  const Localizer localizer(o);
  const auto anchors = test::anchor_layout(8, 3);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> coordinate(0.0, 10.0);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<std::vector<AnchorRange>> inputs;
  for (int k = 0; k < 4000; ++k) {
    auto ranges = test::exact_ranges(anchors, {coordinate(rng), coordinate(rng), 1.5}, 0.05);
    for (auto& r : ranges) r.distance_m += noise(rng);
    if (k % 7 == 0) ranges[k % 8].distance_m += 2.0;  // some outlier searches too
    inputs.push_back(ranges);
  }
  std::vector<Fix> sequential;
  for (const auto& in : inputs) sequential.push_back(localizer.solve(in));

  std::vector<Fix> a(inputs.size()), b(inputs.size());
  std::thread t1([&] {
    for (std::size_t k = 0; k < inputs.size(); ++k) a[k] = localizer.solve(inputs[k]);
  });
  std::thread t2([&] {
    for (std::size_t k = inputs.size(); k-- > 0;) b[k] = localizer.solve(inputs[k]);
  });
  t1.join();
  t2.join();
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    ASSERT_EQ(a[k].ok, sequential[k].ok);
    ASSERT_EQ(b[k].ok, sequential[k].ok);
    EXPECT_EQ(a[k].position, sequential[k].position);
    EXPECT_EQ(b[k].position, sequential[k].position);
    EXPECT_EQ(a[k].rejected_index, sequential[k].rejected_index);
  }
}

}  // namespace
}  // namespace uwb::localization
