#include "uwb/bridge/device_settings.hpp"

#include <gtest/gtest.h>

#include "uwb/bridge/pans_shell_session.hpp"
#include "uwb/bridge/pans_tlv_session.hpp"
#include "uwb/bridge/tiers_session.hpp"

namespace uwb::bridge {
namespace {

TEST(DeviceSettings, MakesTheSessionOfTheProtocol) {
  DeviceSettings s;
  s.port = "/dev/ttyACM0";
  s.anchor_ids = {1, 2, 3};
  EXPECT_NE(dynamic_cast<TiersSession*>(make_session(s).get()), nullptr);
  s.protocol = Protocol::PansShell;
  s.role = DeviceRole::Tag;
  EXPECT_NE(dynamic_cast<PansShellSession*>(make_session(s).get()), nullptr);
  s.protocol = Protocol::PansTlv;
  EXPECT_NE(dynamic_cast<PansTlvSession*>(make_session(s).get()), nullptr);
  EXPECT_EQ(make_session(s)->protocol(), Protocol::PansTlv);
}

TEST(DeviceSettings, RefusesWhatCannotWork) {
  DeviceSettings s;
  s.port = "/dev/ttyACM0";
  EXPECT_THROW(make_session(s), std::invalid_argument);  // tiers-autocal without anchors
  s.anchor_ids = {1, 2};
  s.role = DeviceRole::Tag;
  EXPECT_THROW(make_session(s), std::invalid_argument);  // a tiers-autocal tag
  s.role = DeviceRole::Anchor;
  s.correction.scale = 0.0;
  EXPECT_THROW(make_session(s), std::invalid_argument);
  s.correction.scale = 1.0;
  s.baud = 1234;
  EXPECT_THROW(make_runner(s), std::invalid_argument);
}

TEST(Names, StringsOfTheEnums) {
  EXPECT_STREQ(to_string(Protocol::TiersAutocal), "tiers-autocal");
  EXPECT_STREQ(to_string(Protocol::PansShell), "pans-shell");
  EXPECT_STREQ(to_string(Protocol::PansTlv), "pans-tlv");
  EXPECT_STREQ(to_string(DeviceRole::Tag), "tag");
  EXPECT_STREQ(to_string(DeviceState::Missing), "missing");
  EXPECT_STREQ(to_string(DeviceState::WaitingForRound), "waiting for round");
  EXPECT_STREQ(to_string(DeviceState::EnteringShell), "entering shell");
  EXPECT_STREQ(to_string(DeviceState::TlvMode), "tlv mode");
  EXPECT_STREQ(to_string(StartResult::Busy), "busy: a round is already running");
}

TEST(Clock, WallClockOfAMonotonicTime) {
  const auto t = Clock::now() - std::chrono::seconds(2);
  const auto age = std::chrono::system_clock::now() - wall_clock(t);
  EXPECT_NEAR(std::chrono::duration<double>(age).count(), 2.0, 0.05);
}

TEST(RangeCorrection, ScaleOffsetAndRejection) {
  const RangeCorrection c{1.01, -0.3574};
  EXPECT_NEAR(*c.distance(10.0), 10.1 - 0.3574, 1e-12);
  EXPECT_FALSE(c.distance(0.2));
  EXPECT_FALSE(c.distance(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_NEAR(c.stddev(0.05), 0.0505, 1e-12);
}

}  // namespace
}  // namespace uwb::bridge
