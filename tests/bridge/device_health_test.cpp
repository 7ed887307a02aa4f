// What the bridge puts on /diagnostics for one device: the level an operator acts on, the line
// that says why, and the counters.
#include "uwb/bridge/device_health.hpp"

#include <map>

#include <gtest/gtest.h>

namespace uwb::bridge {
namespace {

DeviceSettings origin_settings() {
  DeviceSettings s;
  s.port = "/dev/ttyACM0";
  s.protocol = Protocol::TiersAutocal;
  s.role = DeviceRole::Anchor;
  s.id = 1;
  s.anchor_ids = {1, 2, 3};
  return s;
}

std::map<std::string, std::string> values_of(const HealthReport& r) {
  return {r.values.begin(), r.values.end()};
}

TEST(DeviceHealth, AnUnpluggedDeviceIsAnErrorNamingThePort) {
  DeviceFacts f;
  f.origin = true;
  f.status.port = "/dev/ttyACM0";
  f.status.state = DeviceState::Missing;
  f.status.detail = "/dev/ttyACM0: No such file or directory";
  f.status.opens = 3;
  f.last_start = "request 7: held";
  const HealthReport r = device_health(origin_settings(), f);
  EXPECT_EQ(r.level, HealthLevel::Error);
  EXPECT_EQ(r.name, "uwb_bridge: anchor 1 (/dev/ttyACM0)");
  EXPECT_EQ(r.hardware_id, "/dev/ttyACM0");
  EXPECT_EQ(r.message, "missing: /dev/ttyACM0: No such file or directory");
  const auto v = values_of(r);
  EXPECT_EQ(v.at("connected"), "false");
  EXPECT_EQ(v.at("origin"), "true");
  EXPECT_EQ(v.at("reopens"), "2");
  EXPECT_EQ(v.at("protocol"), "tiers-autocal");
  EXPECT_EQ(v.at("last_start"), "request 7: held");
  EXPECT_EQ(v.at("last_range_age_s"), "never");
}

TEST(DeviceHealth, ConnectedIsOkAndOpeningIsAWarning) {
  DeviceFacts f;
  f.status.state = DeviceState::Idle;
  f.status.parser.lines_dropped = 4;
  f.last_range_age_s = 3.25;
  HealthReport r = device_health(origin_settings(), f);
  EXPECT_EQ(r.level, HealthLevel::Ok);  // anchors range only when asked: silence is normal
  EXPECT_EQ(values_of(r).at("connected"), "true");
  EXPECT_EQ(values_of(r).at("lines_dropped"), "4");
  EXPECT_EQ(values_of(r).at("last_range_age_s"), "3.2");
  EXPECT_EQ(values_of(r).count("last_start"), 0u);  // not the origin
  f.status.state = DeviceState::Opening;
  EXPECT_EQ(device_health(origin_settings(), f).level, HealthLevel::Warn);
}

TEST(DeviceHealth, ATagThatStoppedDeliveringIsAWarning) {
  DeviceSettings tag;
  tag.port = "/dev/ttyACM4";
  tag.protocol = Protocol::PansShell;
  tag.role = DeviceRole::Tag;
  tag.id = 0x1A01;
  DeviceFacts f;
  f.status.state = DeviceState::Streaming;
  f.last_range_age_s = 0.1;
  EXPECT_EQ(device_health(tag, f).level, HealthLevel::Ok);
  f.last_range_age_s = kTagSilenceWarnS + 0.5;
  const HealthReport r = device_health(tag, f);
  EXPECT_EQ(r.level, HealthLevel::Warn);
  EXPECT_EQ(r.message, "streaming: no ranges for 2.5 s");
  EXPECT_EQ(r.name, "uwb_bridge: tag 6657 (/dev/ttyACM4)");
}

}  // namespace
}  // namespace uwb::bridge
