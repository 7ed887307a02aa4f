// TagOffsetTracker: the per-tag scalar filter of the tag's range offset.
#include <gtest/gtest.h>

#include <cmath>

#include "uwb/localization/tag_offset_tracker.hpp"

namespace uwb::localization {
namespace {

Fix fix_with_offset(double mean, double variance, int anchors) {
  Fix f;
  f.ok = true;
  f.status = FixStatus::kOk;
  f.anchors_used = anchors;
  f.offset_m = mean;
  f.offset_variance_m2 = variance;
  return f;
}

TEST(TagOffsetTracker, NewTagHasItsOffsetFree) {
  const TagOffsetTracker t;
  const OffsetPrior p = t.prior(7, 12.0);
  EXPECT_EQ(p.mean_m, 0.0);
  EXPECT_EQ(p.variance_m2, kFreeOffset);
  EXPECT_FALSE(t.state(7).has_value());
  TagOffsetOptions narrow;  // as before issue #25
  narrow.first_sigma_m = 0.15;
  EXPECT_DOUBLE_EQ(TagOffsetTracker(narrow).prior(7, 12.0).variance_m2, 0.15 * 0.15);
}

TEST(TagOffsetTracker, LearnsFloorsAndGrowsWithTime) {
  TagOffsetTracker t;
  ASSERT_TRUE(t.update(7, 10.0, fix_with_offset(0.18, 0.0001, 8), 2));
  const auto s = t.state(7);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->mean_m, 0.18);
  EXPECT_DOUBLE_EQ(s->variance_m2, 0.03 * 0.03);  // floored
  EXPECT_DOUBLE_EQ(t.prior(7, 10.0).variance_m2, 0.03 * 0.03);
  EXPECT_DOUBLE_EQ(t.prior(7, 110.0).variance_m2, 0.03 * 0.03 + 0.003 * 0.003 * 100.0);
  EXPECT_DOUBLE_EQ(t.prior(7, 2000.0).variance_m2, 0.03 * 0.03 + 0.003 * 0.003 * 1990.0);
  EXPECT_EQ(t.prior(7, 2600.0).variance_m2, kFreeOffset);  // grown beyond 0.15 m: stale, starts over
  EXPECT_EQ(t.prior(7, 2600.0).mean_m, 0.0);
  EXPECT_DOUBLE_EQ(t.prior(7, 5.0).variance_m2, 0.03 * 0.03);  // earlier stamp: no growth
  EXPECT_EQ(t.prior(7, 20.0).mean_m, 0.18);
  EXPECT_EQ(t.prior(8, 20.0).mean_m, 0.0);  // per tag
}

TEST(TagOffsetTracker, IgnoresFixesThatSayNothingAboutTheOffset) {
  TagOffsetTracker t;
  EXPECT_FALSE(t.update(7, 1.0, fix_with_offset(0.2, 0.002, 3), 2));   // < dims + 2 anchors
  EXPECT_FALSE(t.update(7, 1.0, fix_with_offset(0.2, 0.002, 4), 3));
  EXPECT_FALSE(t.update(7, 1.0, fix_with_offset(0.2, 0.0, 8), 2));     // not estimated
  Fix ambiguous = fix_with_offset(0.2, 0.002, 8);
  ambiguous.ambiguous = true;
  EXPECT_FALSE(t.update(7, 1.0, ambiguous, 2));
  Fix failed = fix_with_offset(0.2, 0.002, 8);
  failed.ok = false;
  EXPECT_FALSE(t.update(7, 1.0, failed, 2));
  EXPECT_FALSE(t.state(7).has_value());
  EXPECT_TRUE(t.update(7, 1.0, fix_with_offset(0.2, 0.002, 4), 2));
}

TEST(TagOffsetTracker, ValidatesOptions) {
  EXPECT_EQ(validate_tag_offset_options(TagOffsetOptions{}), nullptr);
  TagOffsetOptions o;
  o.floor_sigma_m = 0.2;  // above the initial prior
  EXPECT_NE(validate_tag_offset_options(o), nullptr);
  o = TagOffsetOptions{};
  o.initial_sigma_m = 0.0;
  EXPECT_NE(validate_tag_offset_options(o), nullptr);
  o = TagOffsetOptions{};
  o.first_sigma_m = NAN;
  EXPECT_NE(validate_tag_offset_options(o), nullptr);
  o.first_sigma_m = 0.0;
  EXPECT_NE(validate_tag_offset_options(o), nullptr);
}

}  // namespace
}  // namespace uwb::localization
