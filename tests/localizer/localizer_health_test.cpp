// What the localizer puts on /diagnostics.
#include "uwb/localizer_node/localizer_health.hpp"

#include <map>

#include <gtest/gtest.h>

namespace uwb::localizer_node {
namespace {

std::map<std::string, std::string> values_of(const dds::Diagnostic& d) { return {d.values.begin(), d.values.end()}; }

TEST(LocalizerHealth, WarnsWithoutAMapAndGivesTheFixRate) {
  LocalizerFacts f;
  f.network = "demo";
  f.now.no_map = 12;
  f.now.tag_updates = 12;
  dds::Diagnostic d = localizer_health(f);
  EXPECT_EQ(d.level, dds::Diagnostic::Warn);
  EXPECT_EQ(d.message, "no anchor map yet (12 tag updates without one)");
  EXPECT_EQ(values_of(d).at("calibration_id"), "none");

  f.has_map = true;
  f.tags = 3;
  f.before = f.now;
  f.now.tag_updates += 60;
  f.now.fixes += 57;
  f.now.outliers_rejected = 2;
  f.now.calibration_id = 5;
  f.period_s = 2.0;
  d = localizer_health(f);
  EXPECT_EQ(d.level, dds::Diagnostic::Ok);
  EXPECT_EQ(d.message, "28.5 fixes/s, 3 tags, map 5");
  EXPECT_EQ(values_of(d).at("fix_rate_hz"), "28.5");
  EXPECT_EQ(values_of(d).at("outliers_left_out"), "2");
}

TEST(LocalizerHealth, UpdatesWithoutFixesAreAWarning) {
  LocalizerFacts f;
  f.network = "demo";
  f.has_map = true;
  f.now.tag_updates = 10;
  f.now.too_few_anchors = 10;
  const dds::Diagnostic d = localizer_health(f);
  EXPECT_EQ(d.level, dds::Diagnostic::Warn);
  EXPECT_EQ(d.message, "10 tag updates in 1 s but no fix (too few anchors: 10, unsolved: 0)");
}

}  // namespace
}  // namespace uwb::localizer_node
