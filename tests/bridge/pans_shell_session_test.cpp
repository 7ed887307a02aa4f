#include "uwb/bridge/pans_shell_session.hpp"

#include <gtest/gtest.h>

#include "contract_bytes.hpp"
#include "session_test_util.hpp"

namespace uwb::bridge {
namespace {

using test::at_ms;
using test::events_of;

const std::vector<test::AnchorText> kAnchors = {
    {0x0001, 0.0, 0.0, 0.0, 3.00}, {0x0002, 10.0, 0.0, 0.0, 7.00}, {0x0003, 0.0, 10.0, 0.0, 8.50}};
const std::string kLine = test::dist_line(kAnchors, test::PosText{2.0, 2.5, 0.0, 50});
const std::string kBanner = "\r\n\r\nDWM1001 TWR Real Time Location System\r\n\r\ndwm> ";

PansShellSession::Config config() {
  PansShellSession::Config c;
  c.role = DeviceRole::Tag;
  c.id = 0x1A2B;
  return c;
}

// Opens and brings the session to streaming: listen, "\r\r", prompt, "lec\r", first line at 1 s.
void bring_up(PansShellSession& s) {
  s.on_open(at_ms(0));
  s.on_tick(at_ms(200));
  ASSERT_EQ(s.take_output(), "\r\r");
  test::feed(s, kBanner, at_ms(250));
  ASSERT_EQ(s.take_output(), "lec\r");
  test::feed(s, "lec\r\ndwm> " + kLine, at_ms(1000));
  ASSERT_EQ(s.state(), DeviceState::Streaming);
}

TEST(PansShellSession, EntersTheShellStartsTheStreamAndDeliversRanges) {
  PansShellSession s(config());
  s.on_open(at_ms(0));
  EXPECT_EQ(s.state(), DeviceState::EnteringShell);
  EXPECT_EQ(s.take_output(), "");  // listens first: a device already streaming is left alone
  EXPECT_EQ(*s.next_deadline(), at_ms(200));
  s.on_tick(at_ms(199));
  EXPECT_EQ(s.take_output(), "");
  s.on_tick(at_ms(200));
  EXPECT_EQ(s.take_output(), "\r\r");  // two \r in one write: well within a second
  test::feed(s, std::string("\x40\x01\x01") + kBanner, at_ms(230));  // TLV answer to the first \r, then the shell
  EXPECT_EQ(s.take_output(), "lec\r");
  EXPECT_EQ(s.state(), DeviceState::StartingStream);
  EXPECT_FALSE(s.tlv_mode_detected());
  test::feed(s, "lec\r\ndwm> ", at_ms(240));
  EXPECT_EQ(s.state(), DeviceState::StartingStream);
  test::feed(s, kLine, at_ms(340));
  EXPECT_EQ(s.state(), DeviceState::Streaming);
  test::feed(s, kLine, at_ms(440));

  const auto batches = events_of<RangeBatch>(s);
  ASSERT_EQ(batches.size(), 2u);
  const RangeBatch& b = batches[0];
  EXPECT_EQ(b.round, 0u);
  EXPECT_EQ(b.stamp, at_ms(340));
  ASSERT_EQ(b.ranges.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(b.ranges[i].initiator, 0x1A2B);
    EXPECT_EQ(b.ranges[i].responder, kAnchors[i].id);
    EXPECT_EQ(b.ranges[i].kind, RangeKind::AnchorTag);
    EXPECT_FLOAT_EQ(b.ranges[i].distance, static_cast<float>(kAnchors[i].d));
    EXPECT_EQ(b.ranges[i].samples, 1);
    EXPECT_EQ(b.ranges[i].stddev, 0.0f);
  }
  ASSERT_TRUE(b.position);
  EXPECT_DOUBLE_EQ(b.position->y, 2.5);
  EXPECT_EQ(b.position->quality, 50);
  EXPECT_EQ(s.updates_delivered(), 2u);
}

TEST(PansShellSession, RetriesEntryWithBackoffAndAThirdReturn) {
  PansShellSession s(config());
  s.on_open(at_ms(0));
  s.on_tick(at_ms(200));
  EXPECT_EQ(s.take_output(), "\r\r");
  // No prompt: retries at 0.5, 1, 2, 4, 4 s intervals, each with a third \r for a sleeping device.
  long t = 200;
  for (long wait : {500, 1000, 2000, 4000, 4000}) {
    EXPECT_EQ(*s.next_deadline(), at_ms(t + wait));
    s.on_tick(at_ms(t + wait - 1));
    EXPECT_EQ(s.take_output(), "");
    t += wait;
    s.on_tick(at_ms(t));
    EXPECT_EQ(s.take_output(), "\r\r\r");
    EXPECT_EQ(s.state(), DeviceState::EnteringShell);
  }
  test::feed(s, "dwm> ", at_ms(t + 10));
  EXPECT_EQ(s.take_output(), "lec\r");
}

TEST(PansShellSession, ReportsTlvModeWhenOnlyTlvAnswersCome) {
  PansShellSession s(config());
  s.on_open(at_ms(0));
  s.on_tick(at_ms(200));
  s.take_output();
  test::feed(s, "\x40\x01\x01\x40\x01\x01", at_ms(210));
  EXPECT_EQ(s.state(), DeviceState::EnteringShell);  // not yet: the prompt may still come
  s.on_tick(at_ms(700));
  EXPECT_EQ(s.state(), DeviceState::TlvMode);
  EXPECT_TRUE(s.tlv_mode_detected());
  EXPECT_NE(s.detail().find("TLV mode"), std::string::npos);
  EXPECT_EQ(s.take_output(), "\r\r\r");  // and keeps trying
  test::feed(s, "dwm> ", at_ms(710));
  EXPECT_FALSE(s.tlv_mode_detected());
  EXPECT_EQ(s.state(), DeviceState::StartingStream);
}

TEST(PansShellSession, ADeviceAlreadyStreamingIsNotToggledOff) {
  PansShellSession s(config());
  s.on_open(at_ms(0));
  test::feed(s, kLine.substr(10), at_ms(50));  // the tail of a line from before we opened
  test::feed(s, kLine, at_ms(100));
  EXPECT_EQ(s.state(), DeviceState::Streaming);
  s.on_tick(at_ms(200));
  EXPECT_EQ(s.take_output(), "");  // no "\r\r", no "lec"
  EXPECT_EQ(events_of<RangeBatch>(s).size(), 1u);
  EXPECT_EQ(s.parser_stats().lines_ignored, 1u);  // the tail: not a DIST line
}

TEST(PansShellSession, SendsLecAgainWhenTheStreamDoesNotStart) {
  PansShellSession s(config());
  s.on_open(at_ms(0));
  s.on_tick(at_ms(200));
  s.take_output();
  test::feed(s, "dwm> ", at_ms(220));
  EXPECT_EQ(s.take_output(), "lec\r");
  s.on_tick(at_ms(1719));
  EXPECT_EQ(s.take_output(), "");
  s.on_tick(at_ms(1720));  // the first lec stopped a stream that was running
  EXPECT_EQ(s.take_output(), "lec\r");
  s.on_tick(at_ms(3220));  // still nothing: start over
  EXPECT_EQ(s.take_output(), "\r\r");
  EXPECT_EQ(s.state(), DeviceState::EnteringShell);
}

TEST(PansShellSession, StallReentersTheShell) {
  PansShellSession s(config());
  bring_up(s);
  s.on_tick(at_ms(2999));
  EXPECT_EQ(s.take_output(), "");
  s.on_tick(at_ms(3000));
  EXPECT_EQ(s.take_output(), "\r\r");
  EXPECT_EQ(s.state(), DeviceState::EnteringShell);
  EXPECT_NE(s.detail().find("no DIST line"), std::string::npos);
}

TEST(PansShellSession, TlvAnswerWhileStreamingMeansAReboot) {
  PansShellSession s(config());
  bring_up(s);
  test::feed(s, "\x40\x01\x01", at_ms(1100));
  EXPECT_EQ(s.take_output(), "\r\r");
  EXPECT_EQ(s.state(), DeviceState::EnteringShell);
}

TEST(PansShellSession, ReconnectReinitialises) {
  PansShellSession s(config());
  bring_up(s);
  test::feed(s, kLine.substr(0, 30), at_ms(1050));
  s.on_close(at_ms(1100));
  EXPECT_FALSE(s.next_deadline());
  test::feed(s, kLine, at_ms(1150));  // ignored while closed
  s.on_open(at_ms(5000));
  EXPECT_EQ(s.state(), DeviceState::EnteringShell);
  s.on_tick(at_ms(5200));
  EXPECT_EQ(s.take_output(), "\r\r");
  test::feed(s, kLine.substr(30), at_ms(5300));  // the old half line is gone: this one is garbage
  events_of<RangeBatch>(s);
  test::feed(s, "dwm> ", at_ms(5400));
  EXPECT_EQ(s.take_output(), "lec\r");
}

TEST(PansShellSession, AnchorRoleGivesAnchorAnchorRangesAndCorrectionApplies) {
  auto c = config();
  c.role = DeviceRole::Anchor;
  c.id = 7;
  c.correction = RangeCorrection{1.0, -3.1};  // the first anchor (3.00 m) comes out negative
  PansShellSession s(c);
  s.on_open(at_ms(0));
  test::feed(s, kLine, at_ms(10));
  const auto b = events_of<RangeBatch>(s);
  ASSERT_EQ(b.size(), 1u);
  ASSERT_EQ(b[0].ranges.size(), 2u);
  EXPECT_EQ(b[0].ranges[0].kind, RangeKind::AnchorAnchor);
  EXPECT_EQ(b[0].ranges[0].initiator, 7);
  EXPECT_EQ(b[0].ranges[0].responder, 2);
  EXPECT_NEAR(b[0].ranges[0].distance, 3.9, 1e-6);
  EXPECT_EQ(s.ranges_rejected(), 1u);
}

TEST(PansShellSession, RejectsBadTimings) {
  auto c = config();
  c.timing.stall = Duration::zero();
  EXPECT_THROW(PansShellSession{c}, std::invalid_argument);
  c = config();
  c.timing.entry_max = std::chrono::milliseconds(100);
  EXPECT_THROW(PansShellSession{c}, std::invalid_argument);
}

}  // namespace
}  // namespace uwb::bridge
