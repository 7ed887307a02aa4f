#include <cmath>
#include "uwb/bridge/tiers_session.hpp"

#include <gtest/gtest.h>

#include "contract_bytes.hpp"
#include "session_test_util.hpp"

namespace uwb::bridge {
namespace {

using test::at_ms;
using test::events_of;

TiersSession::Config config(std::vector<uint16_t> ids = {1, 2, 3, 4}) {
  TiersSession::Config c;
  c.anchor_ids = std::move(ids);
  return c;
}

TEST(TiersSession, StartWritesSAndTheMatrixBecomesOneRound) {
  TiersSession s(config({11, 22, 33}));
  s.on_open(at_ms(0));
  EXPECT_EQ(s.state(), DeviceState::Idle);
  EXPECT_EQ(s.start_round(at_ms(10)), StartResult::Started);
  EXPECT_EQ(s.take_output(), "S");
  EXPECT_EQ(s.state(), DeviceState::WaitingForRound);
  EXPECT_EQ(s.start_round(at_ms(20)), StartResult::Busy);
  EXPECT_EQ(s.take_output(), "");

  test::Matrix m = test::full_matrix(3);
  m[2][0].reset();  // one pair missing
  m[0][1]->sd.reset();
  test::feed(s, "responder becomes initiator and viceversa\r\n", at_ms(500));
  test::feed(s, test::tiers_matrix(m) + "Waiting for Start order\r\n", at_ms(1000));
  const auto batches = events_of<RangeBatch>(s);
  ASSERT_EQ(batches.size(), 1u);
  const RangeBatch& b = batches[0];
  EXPECT_EQ(b.round, 1u);
  EXPECT_TRUE(b.requested);
  EXPECT_EQ(b.stamp, at_ms(1000));
  ASSERT_EQ(b.ranges.size(), 5u);  // 3×2 ordered pairs, one missing
  const std::vector<uint16_t> ids = {11, 22, 33};
  std::size_t k = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      if (i == j || !m[i][j]) continue;
      const Range& r = b.ranges[k++];
      EXPECT_EQ(r.initiator, ids[i]);
      EXPECT_EQ(r.responder, ids[j]);
      EXPECT_EQ(r.kind, RangeKind::AnchorAnchor);
      EXPECT_FLOAT_EQ(r.distance, m[i][j]->mean / 100.0f);
      EXPECT_FLOAT_EQ(r.stddev, m[i][j]->sd ? static_cast<float>(*m[i][j]->sd / 100.0 * std::sqrt(5.0 / 4.0)) : 0.0f);
      EXPECT_EQ(r.samples, 5);
      EXPECT_EQ(r.quality, 0);
    }
  }
  EXPECT_EQ(s.state(), DeviceState::Idle);
  EXPECT_EQ(s.rounds_delivered(), 1u);

  ASSERT_EQ(s.start_round(at_ms(2000)), StartResult::Started);
  test::feed(s, test::tiers_matrix(m), at_ms(3000));
  const auto second = events_of<RangeBatch>(s);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].round, 2u);
}

TEST(TiersSession, AppliesTheRangeCorrection) {
  auto c = config({1, 2});
  c.correction = RangeCorrection{1.02, -0.3574};
  c.samples_per_pair = 50;
  TiersSession s(c);
  s.on_open(at_ms(0));
  s.start_round(at_ms(0));
  test::Matrix m(2, std::vector<std::optional<test::Cm>>(2));
  m[0][1] = test::Cm{1000, 4};
  m[1][0] = test::Cm{20, 1};  // 0.20 m * 1.02 - 0.3574 < 0: rejected
  test::feed(s, test::tiers_matrix(m), at_ms(900));
  const auto b = events_of<RangeBatch>(s);
  ASSERT_EQ(b.size(), 1u);
  ASSERT_EQ(b[0].ranges.size(), 1u);
  EXPECT_NEAR(b[0].ranges[0].distance, 10.0 * 1.02 - 0.3574, 1e-5);
  EXPECT_NEAR(b[0].ranges[0].stddev, 0.04 * 1.02 * std::sqrt(50.0 / 49.0), 1e-6);
  EXPECT_EQ(b[0].ranges[0].samples, 50);
  EXPECT_EQ(s.ranges_rejected(), 1u);
}

TEST(TiersSession, RoundTimesOut) {
  auto c = config();
  c.round_timeout = std::chrono::milliseconds(2500);
  TiersSession s(c);
  s.on_open(at_ms(0));
  s.start_round(at_ms(100));
  ASSERT_TRUE(s.next_deadline());
  EXPECT_EQ(*s.next_deadline(), at_ms(2600));
  s.on_tick(at_ms(2599));
  EXPECT_TRUE(s.take_events().empty());
  s.on_tick(at_ms(2600));
  const auto f = events_of<RoundFailure>(s);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].reason, "no matrix within 2.5 s");
  EXPECT_EQ(s.state(), DeviceState::Idle);
  EXPECT_FALSE(s.next_deadline());
  // A matrix that arrives late is still a measured round, not an answer.
  test::feed(s, test::tiers_matrix(test::full_matrix(4)), at_ms(4000));
  const auto b = events_of<RangeBatch>(s);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_FALSE(b[0].requested);
}

TEST(TiersSession, AbortStopsWaiting) {
  TiersSession s(config());
  s.on_open(at_ms(0));
  EXPECT_FALSE(s.abort_round(at_ms(0)));
  s.start_round(at_ms(0));
  s.take_output();
  EXPECT_TRUE(s.abort_round(at_ms(300)));
  const auto f = events_of<RoundFailure>(s);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].reason, "aborted");
  EXPECT_EQ(s.state(), DeviceState::Idle);
  EXPECT_EQ(s.take_output(), "");  // nothing can stop the firmware; nothing is written
  test::feed(s, test::tiers_matrix(test::full_matrix(4)), at_ms(1000));
  const auto b = events_of<RangeBatch>(s);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_FALSE(b[0].requested);
}

TEST(TiersSession, LosingTheDeviceFailsTheRoundAndReopeningStartsClean) {
  TiersSession s(config({1, 2}));
  s.on_open(at_ms(0));
  s.start_round(at_ms(0));
  const std::string text = test::tiers_matrix(test::full_matrix(2));
  test::feed(s, text.substr(0, 20), at_ms(100));
  s.on_close(at_ms(200));
  const auto f = events_of<RoundFailure>(s);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].reason, "device disconnected during the round");
  EXPECT_EQ(s.start_round(at_ms(300)), StartResult::Held);
  EXPECT_EQ(s.take_output(), "");
  s.on_open(at_ms(400));
  EXPECT_EQ(s.take_output(), "S");  // the held START, at once
  test::feed(s, text.substr(20), at_ms(500));  // the rest of the old matrix: garbage now
  EXPECT_TRUE(events_of<RangeBatch>(s).empty());
  EXPECT_EQ(s.start_round(at_ms(600)), StartResult::Busy);
  test::feed(s, text, at_ms(900));
  const auto b = events_of<RangeBatch>(s);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_TRUE(b[0].requested);
}

// Unplugged just before START, back 2 s later: the round runs. Back too late: a failure says why.
TEST(TiersSession, StartWhileDisconnectedIsHeldForTheRoundTimeout) {
  TiersSession s(config({1, 2}));
  EXPECT_EQ(s.start_round(at_ms(0)), StartResult::Held);
  EXPECT_EQ(s.start_round(at_ms(10)), StartResult::Busy);
  EXPECT_EQ(s.next_deadline(), at_ms(10000));
  s.on_tick(at_ms(2000));
  EXPECT_TRUE(events_of<RoundFailure>(s).empty());
  s.on_open(at_ms(2000));
  EXPECT_EQ(s.take_output(), "S");
  EXPECT_EQ(s.state(), DeviceState::WaitingForRound);
  EXPECT_EQ(s.next_deadline(), at_ms(12000));  // the round's own timeout starts when it is written
  test::feed(s, test::tiers_matrix(test::full_matrix(2)), at_ms(3000));
  const auto b = events_of<RangeBatch>(s);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_TRUE(b[0].requested);

  TiersSession late(config({1, 2}));
  EXPECT_EQ(late.start_round(at_ms(0)), StartResult::Held);
  late.on_tick(at_ms(9999));
  EXPECT_TRUE(events_of<RoundFailure>(late).empty());
  late.on_tick(at_ms(10000));
  const auto f = events_of<RoundFailure>(late);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].reason, "START not written: the device stayed disconnected for 10 s");
  late.on_open(at_ms(11000));
  EXPECT_EQ(late.take_output(), "");  // expired: nothing goes out
  EXPECT_EQ(late.next_deadline(), std::nullopt);
}

TEST(TiersSession, AHeldStartCanBeAborted) {
  TiersSession s(config({1, 2}));
  EXPECT_EQ(s.start_round(at_ms(0)), StartResult::Held);
  EXPECT_TRUE(s.abort_round(at_ms(100)));
  const auto f = events_of<RoundFailure>(s);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].reason, "aborted before the device was back");
  s.on_open(at_ms(200));
  EXPECT_EQ(s.take_output(), "");
  EXPECT_FALSE(s.abort_round(at_ms(300)));
}

TEST(TiersSession, GarbledMatrixIsReportedInTheDetail) {
  TiersSession s(config({1, 2}));
  s.on_open(at_ms(0));
  s.start_round(at_ms(0));
  test::feed(s, "0 , 0 , 0 , 0 , 3 , 2\x01 , 0 , 3 , \r\n 3 , 230 , 0 , 1 , 0 , 0 , 0 , 0 , \r\n \r\n ", at_ms(900));
  EXPECT_TRUE(events_of<RangeBatch>(s).empty());
  EXPECT_EQ(s.parser_stats().frames_dropped, 1u);
  EXPECT_NE(s.detail().find("garbled"), std::string::npos);
  EXPECT_EQ(s.state(), DeviceState::WaitingForRound);  // still waiting: the timeout decides
}

TEST(TiersSession, RejectsBadConfiguration) {
  EXPECT_THROW(TiersSession(config({})), std::invalid_argument);
  EXPECT_THROW(TiersSession(config({1, 2, 1})), std::invalid_argument);
  auto c = config();
  c.round_timeout = Duration::zero();
  EXPECT_THROW(TiersSession{c}, std::invalid_argument);
}

}  // namespace
}  // namespace uwb::bridge
