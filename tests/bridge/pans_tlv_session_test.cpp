#include "uwb/bridge/pans_tlv_session.hpp"

#include <gtest/gtest.h>

#include "contract_bytes.hpp"
#include "session_test_util.hpp"

namespace uwb::bridge {
namespace {

using test::at_ms;
using test::events_of;

const std::string kRequest("\x0C\x00", 2);
const test::TlvPos kOwn{2000, 2500, 0, 60};
const std::vector<test::TlvTagEntry> kEntries = {
    {0x0001, 3000, 100, {0, 0, 0, 100}}, {0x0002, 7000, 95, {10000, 0, 0, 100}}, {0x0003, 8500, 250, {0, 10000, 0, 100}}};

PansTlvSession::Config config() {
  PansTlvSession::Config c;
  c.id = 0x1A2B;
  return c;
}

TEST(PansTlvSession, PollsAtTenHertzAndDeliversTagRanges) {
  PansTlvSession s(config());
  s.on_open(at_ms(0));
  EXPECT_EQ(s.state(), DeviceState::Polling);
  EXPECT_EQ(s.take_output(), kRequest);  // one write: the frame ends on UART idle
  test::feed(s, test::tlv_tag_reply(kOwn, kEntries), at_ms(5));
  const auto b = events_of<RangeBatch>(s);
  ASSERT_EQ(b.size(), 1u);
  ASSERT_EQ(b[0].ranges.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(b[0].ranges[i].initiator, 0x1A2B);
    EXPECT_EQ(b[0].ranges[i].responder, kEntries[i].addr);
    EXPECT_EQ(b[0].ranges[i].kind, RangeKind::AnchorTag);
    EXPECT_FLOAT_EQ(b[0].ranges[i].distance, kEntries[i].dist_mm / 1000.0f);
  }
  EXPECT_EQ(b[0].ranges[1].quality, 95);
  EXPECT_EQ(b[0].ranges[2].quality, 100);  // 250 clamped to the contract's 0..100
  ASSERT_TRUE(b[0].position);
  EXPECT_DOUBLE_EQ(b[0].position->x, 2.0);
  EXPECT_DOUBLE_EQ(b[0].position->y, 2.5);

  EXPECT_EQ(*s.next_deadline(), at_ms(100));
  s.on_tick(at_ms(99));
  EXPECT_EQ(s.take_output(), "");
  for (int k = 1; k <= 5; ++k) {
    s.on_tick(at_ms(100 * k));
    EXPECT_EQ(s.take_output(), kRequest) << k;
    test::feed(s, test::tlv_tag_reply(kOwn, kEntries), at_ms(100 * k + 3));
  }
  EXPECT_EQ(events_of<RangeBatch>(s).size(), 5u);
  EXPECT_EQ(s.requests_sent(), 6u);
}

TEST(PansTlvSession, OneRequestInFlightAndMissesAreReported) {
  PansTlvSession s(config());
  s.on_open(at_ms(0));
  s.take_output();
  // No reply: polls at 100..400 are skipped (reply_timeout 500 ms), the one at 500 goes out.
  for (int t = 100; t < 500; t += 100) {
    s.on_tick(at_ms(t));
    EXPECT_EQ(s.take_output(), "") << t;
  }
  s.on_tick(at_ms(500));
  EXPECT_EQ(s.take_output(), kRequest);
  EXPECT_EQ(s.replies_missed(), 1u);
  for (int k = 2; k <= 10; ++k) s.on_tick(at_ms(500 * k));
  EXPECT_EQ(s.replies_missed(), 10u);
  EXPECT_NE(s.detail().find("no reply"), std::string::npos);
  test::feed(s, test::tlv_tag_reply(kOwn, kEntries), at_ms(5010));
  EXPECT_EQ(s.detail(), "");
}

TEST(PansTlvSession, IdleEndsAReplyWithoutRanges) {
  PansTlvSession s(config());
  s.on_open(at_ms(0));
  s.take_output();
  const std::vector<uint8_t> pos_only = {0x40, 0x01, 0x00, 0x41, 0x0D, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, 9};
  test::feed(s, pos_only, at_ms(5));
  EXPECT_EQ(*s.next_deadline(), at_ms(15));  // idle gap
  s.on_tick(at_ms(15));
  EXPECT_TRUE(events_of<RangeBatch>(s).empty());  // no ranges: nothing to publish
  EXPECT_EQ(s.parser_stats().frames_ok, 1u);
  EXPECT_EQ(*s.next_deadline(), at_ms(100));
  s.on_tick(at_ms(100));
  EXPECT_EQ(s.take_output(), kRequest);  // answered: the next poll is not skipped
}

TEST(PansTlvSession, ReplySplitAcrossReadsIsJoined) {
  PansTlvSession s(config());
  s.on_open(at_ms(0));
  const auto reply = test::tlv_tag_reply(kOwn, kEntries);
  const std::vector<uint8_t> a(reply.begin(), reply.begin() + 30), b(reply.begin() + 30, reply.end());
  test::feed(s, a, at_ms(3));
  s.on_tick(at_ms(5));  // 2 ms later: not idle yet
  test::feed(s, b, at_ms(6));
  EXPECT_EQ(events_of<RangeBatch>(s).size(), 1u);
}

TEST(PansTlvSession, TruncatedReplyIsDroppedAtIdle) {
  PansTlvSession s(config());
  s.on_open(at_ms(0));
  const auto reply = test::tlv_tag_reply(kOwn, kEntries);
  test::feed(s, std::vector<uint8_t>(reply.begin(), reply.begin() + 30), at_ms(3));
  s.on_tick(at_ms(13));
  EXPECT_EQ(s.parser_stats().frames_dropped, 1u);
  test::feed(s, reply, at_ms(50));
  EXPECT_EQ(events_of<RangeBatch>(s).size(), 1u);
}

TEST(PansTlvSession, ErrorRepliesAreReported) {
  PansTlvSession s(config());
  s.on_open(at_ms(0));
  test::feed(s, std::vector<uint8_t>{0x40, 0x01, 0x04}, at_ms(4));
  EXPECT_EQ(s.detail(), "the device answered error 4 (busy)");
  EXPECT_TRUE(events_of<RangeBatch>(s).empty());
}

TEST(PansTlvSession, AnchorRepliesGiveAnchorAnchorRangesToTheLow16Bits) {
  auto c = config();
  c.id = 5;
  c.correction = RangeCorrection{1.0, 0.1};
  PansTlvSession s(c);
  s.on_open(at_ms(0));
  test::feed(s, test::tlv_anchor_reply(kOwn, {{0xDECA00000000ABCDull, 12000, 100}}), at_ms(4));
  const auto b = events_of<RangeBatch>(s);
  ASSERT_EQ(b.size(), 1u);
  ASSERT_EQ(b[0].ranges.size(), 1u);
  EXPECT_EQ(b[0].ranges[0].kind, RangeKind::AnchorAnchor);
  EXPECT_EQ(b[0].ranges[0].initiator, 5);
  EXPECT_EQ(b[0].ranges[0].responder, 0xABCD);
  EXPECT_NEAR(b[0].ranges[0].distance, 12.1, 1e-5);
}

TEST(PansTlvSession, ADeviceInShellModeIsSentQuit) {
  PansTlvSession s(config());
  s.on_open(at_ms(0));
  s.take_output();
  test::feed(s, "\r\ndwm> ", at_ms(5));
  EXPECT_EQ(s.take_output(), "quit\r");
  test::feed(s, "dwm> ", at_ms(300));
  EXPECT_EQ(s.take_output(), "");  // at most once a second
  test::feed(s, "dwm> ", at_ms(1100));
  EXPECT_EQ(s.take_output(), "quit\r");
  EXPECT_NE(s.detail().find("shell mode"), std::string::npos);
}

TEST(PansTlvSession, ReconnectSendsARequestAtOnce) {
  PansTlvSession s(config());
  s.on_open(at_ms(0));
  s.take_output();
  const auto reply = test::tlv_tag_reply(kOwn, kEntries);
  test::feed(s, std::vector<uint8_t>(reply.begin(), reply.begin() + 30), at_ms(3));
  s.on_close(at_ms(4));
  EXPECT_FALSE(s.next_deadline());
  s.on_tick(at_ms(200));
  EXPECT_EQ(s.take_output(), "");
  s.on_open(at_ms(1000));
  EXPECT_EQ(s.take_output(), kRequest);
  test::feed(s, std::vector<uint8_t>(reply.begin() + 30, reply.end()), at_ms(1003));  // old tail: garbage
  EXPECT_TRUE(events_of<RangeBatch>(s).empty());
  test::feed(s, reply, at_ms(1100));
  EXPECT_EQ(events_of<RangeBatch>(s).size(), 1u);
}

}  // namespace
}  // namespace uwb::bridge
