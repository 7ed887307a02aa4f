// What the calibrator puts on /diagnostics.
#include "uwb/calibrator_node/calibrator_health.hpp"

#include <map>

#include <gtest/gtest.h>

namespace uwb::calibrator_node {
namespace {

std::map<std::string, std::string> values_of(const dds::Diagnostic& d) { return {d.values.begin(), d.values.end()}; }

StoredMap map_at(double stamp_s) {
  StoredMap m;
  m.calibration_id = 4;
  m.residual_rms = 0.0123;
  m.stamp_s = stamp_s;
  calibration::AnchorEstimate a;
  a.id = 1;
  a.range_offset = 0.012;
  m.anchors.push_back(a);
  a.id = 2;
  a.range_offset = -0.003;
  m.anchors.push_back(a);
  return m;
}

TEST(CalibratorHealth, OkWithAFreshMapAndWarnWithoutOrWhenOld) {
  CalibratorFacts f;
  f.network = "demo";
  f.phase = "idle";
  f.period_s = 5;
  f.now_s = 1000;
  dds::Diagnostic d = calibrator_health(f);
  EXPECT_EQ(d.level, dds::Diagnostic::Warn);
  EXPECT_EQ(d.message, "no anchor map yet");
  EXPECT_EQ(d.name, "uwb_calibrator: demo");

  f.map = map_at(996);
  f.stats.maps = 4;
  d = calibrator_health(f);
  EXPECT_EQ(d.level, dds::Diagnostic::Ok);
  EXPECT_EQ(d.message, "map 4, residual 0.012 m");
  const auto v = values_of(d);
  EXPECT_EQ(v.at("map_age_s"), "4.0");
  EXPECT_EQ(v.at("range_offsets_m"), "1 +0.012, 2 -0.003");
  EXPECT_EQ(v.at("maps"), "4");
  EXPECT_EQ(v.at("last_failure"), "none");

  f.now_s = 1020;  // 24 s > 3 periods
  d = calibrator_health(f);
  EXPECT_EQ(d.level, dds::Diagnostic::Warn);
  EXPECT_EQ(d.message, "map 4 is 24 s old (period 5 s)");
}

TEST(CalibratorHealth, ALastFailureIsAWarningWithItsReason) {
  CalibratorFacts f;
  f.network = "demo";
  f.map = map_at(0);
  f.last_failure = "no ranges within 10 s: the origin anchor's bridge reports its device /dev/ttyACM0 not connected";
  const dds::Diagnostic d = calibrator_health(f);
  EXPECT_EQ(d.level, dds::Diagnostic::Warn);
  EXPECT_EQ(d.message, "last request failed: " + f.last_failure);
  EXPECT_EQ(values_of(d).at("last_failure"), f.last_failure);
}

}  // namespace
}  // namespace uwb::calibrator_node
