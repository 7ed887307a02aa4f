// The calibrator's protocol without DDS: START, ABORT, rounds, timeouts, the period and the
// odometry trigger, driven by hand-made times.
#include "uwb/calibrator_node/coordinator.hpp"

#include <gtest/gtest.h>

namespace uwb::calibrator_node {
namespace {

using Clock = Coordinator::Clock;
using State = Coordinator::State;
using std::chrono::milliseconds;
using std::chrono::seconds;

const Clock::time_point t0 = Clock::time_point{} + std::chrono::hours(1);
constexpr double kWall = 1.7e9;  // the wall clock in these tests, s

CoordinatorOptions options(double period_s = 0.0) {
  CoordinatorOptions o;
  o.period_s = period_s;
  o.round_timeout_s = 5.0;
  o.measurements_per_pair = 5;
  o.odometry_min_interval_s = 3.0;
  o.anchors = 4;
  return o;
}

void expect_status(const Coordinator::Actions& a, std::size_t k, uint32_t id, State state, const std::string& message = "") {
  ASSERT_GT(a.statuses.size(), k);
  EXPECT_EQ(a.statuses[k].request_id, id);
  EXPECT_EQ(a.statuses[k].state, state);
  EXPECT_EQ(a.statuses[k].message, message);
}

TEST(Coordinator, AStartIsMeasuredSolvedAndDoneOnce) {
  Coordinator c(options(), t0);
  auto a = c.on_start(7, 0, t0);
  expect_status(a, 0, 7, State::Measuring);
  EXPECT_EQ(c.phase(), Coordinator::Phase::Measuring);
  EXPECT_TRUE(c.on_start(7, 0, t0 + milliseconds(250)).statuses.empty());  // uwb_ctl repeats it
  EXPECT_EQ(c.stats().repeated_starts, 1u);
  a = c.on_round(1, kWall, kWall);
  expect_status(a, 0, 7, State::Solving);
  ASSERT_TRUE(a.solve);
  EXPECT_EQ(*a.solve, 7u);
  a = c.on_solved(7, true, "2 pair(s) discounted", t0 + seconds(1));
  expect_status(a, 0, 7, State::Done, "2 pair(s) discounted");
  EXPECT_EQ(c.phase(), Coordinator::Phase::Idle);
  EXPECT_EQ(c.stats().maps, 1u);
  EXPECT_EQ(c.stats().commands, 2u);
}

TEST(Coordinator, ANewerRequestSupersedesAndAPeriodicStartJoins) {
  Coordinator c(options(), t0);
  c.on_start(7, 0, t0);
  EXPECT_TRUE(c.on_start(0, 0, t0 + milliseconds(10)).statuses.empty());  // joins request 7
  const auto a = c.on_start(8, 3, t0 + milliseconds(20));
  expect_status(a, 0, 7, State::Failed, "superseded by request 8");
  expect_status(a, 1, 8, State::Measuring);
  EXPECT_EQ(c.stats().failures, 1u);
  EXPECT_EQ(*c.on_round(1, 0.0, kWall).solve, 8u);
}

// The round being solved ends as it ends; a START that came meanwhile is measured next, its round
// solved for it and answered DONE (or FAILED at its timeout), not counted as periodic.
TEST(Coordinator, AStartWhileARoundIsSolvingIsMeasuredNextAndAnswered) {
  Coordinator c(options(10.0), t0);
  auto a = c.on_round(1, kWall, kWall);  // nobody asked: a periodic round, being solved
  ASSERT_TRUE(a.solve);
  EXPECT_EQ(*a.solve, 0u);
  expect_status(c.on_start(7, 0, t0 + milliseconds(5)), 0, 7, State::Measuring);
  a = c.on_solved(0, true, "", t0 + milliseconds(10));
  expect_status(a, 0, 0, State::Done);
  ASSERT_EQ(a.statuses.size(), 1u);
  EXPECT_EQ(c.phase(), Coordinator::Phase::Measuring);
  EXPECT_TRUE(c.on_start(7, 0, t0 + milliseconds(250)).statuses.empty());  // uwb_ctl's repeat
  a = c.on_tick(t0 + milliseconds(300), 2, "");
  expect_status(a, 0, 7, State::Measuring);  // its progress goes on
  EXPECT_FALSE(a.send_start);
  a = c.on_round(2, kWall + 1.0, kWall + 1.0);
  ASSERT_TRUE(a.solve);
  EXPECT_EQ(*a.solve, 7u);
  expect_status(a, 0, 7, State::Solving);
  expect_status(c.on_solved(7, true, "", t0 + seconds(1)), 0, 7, State::Done);
  EXPECT_EQ(c.phase(), Coordinator::Phase::Idle);

  // An operator's round being solved: its DONE, then the newer request measured, FAILED at its
  // timeout when no round comes.
  Coordinator d(options(), t0);
  d.on_start(8, 0, t0);
  ASSERT_EQ(*d.on_round(1, kWall, kWall).solve, 8u);
  a = d.on_start(9, 0, t0 + milliseconds(20));
  ASSERT_EQ(a.statuses.size(), 1u);  // 8 is not superseded: its round is in
  expect_status(a, 0, 9, State::Measuring);
  a = d.on_solved(8, false, "degenerate", t0 + milliseconds(30));
  ASSERT_EQ(a.statuses.size(), 1u);
  expect_status(a, 0, 8, State::Failed, "degenerate");
  EXPECT_EQ(d.phase(), Coordinator::Phase::Measuring);
  a = d.on_tick(t0 + milliseconds(5100), 2, "");
  ASSERT_EQ(a.statuses.size(), 1u);
  EXPECT_EQ(a.statuses[0].request_id, 9u);
  EXPECT_EQ(a.statuses[0].state, State::Failed);
  EXPECT_EQ(d.stats().timeouts, 1u);
  EXPECT_EQ(d.phase(), Coordinator::Phase::Idle);
}

TEST(Coordinator, AbortAndUnknownCommands) {
  Coordinator c(options(), t0);
  EXPECT_TRUE(c.on_abort(3).statuses.empty());  // nothing being measured
  c.on_start(31, 0, t0);
  expect_status(c.on_abort(32), 0, 31, State::Idle, "aborted by request 32");
  EXPECT_EQ(c.phase(), Coordinator::Phase::Idle);
  expect_status(c.on_unknown_command(9, 33), 0, 33, State::Failed, "unknown command code 9 (expected START=0 or ABORT=1)");
  EXPECT_EQ(c.stats().unknown_commands, 1u);
}

TEST(Coordinator, ARoundThatNeverComesFailsWithTheOriginBridgesReport) {
  Coordinator c(options(), t0);
  c.on_start(5, 0, t0);
  dds::Diagnostic origin;
  origin.level = dds::Diagnostic::Error;
  origin.message = "missing: /dev/ttyACM0";
  origin.hardware_id = "/dev/ttyACM0";
  origin.add("origin", "true");
  origin.add("connected", "false");
  c.on_diagnostic(origin, t0 + seconds(4));
  auto a = c.on_tick(t0 + milliseconds(300), 2, "");
  expect_status(a, 0, 5, State::Measuring);  // progress
  EXPECT_GT(a.statuses[0].progress, 0.0f);
  EXPECT_TRUE(c.on_tick(t0 + milliseconds(350), 2, "").statuses.empty());  // every 200 ms only
  a = c.on_tick(t0 + milliseconds(5100), 2, "");
  expect_status(a, 0, 5, State::Failed,
                "no ranges within 5 s: the origin anchor's bridge reports its device /dev/ttyACM0 not connected "
                "(missing: /dev/ttyACM0)");
  EXPECT_EQ(c.stats().timeouts, 1u);
  EXPECT_EQ(c.phase(), Coordinator::Phase::Idle);
}

TEST(Coordinator, RoundsOutOfOrderAreDroppedUnlessTheClockWasSetBack) {
  Coordinator c(options(), t0);
  const auto first = c.on_round(1, kWall, kWall);
  ASSERT_TRUE(first.solve);
  EXPECT_EQ(*first.solve, 0u);  // nobody asked: published with request 0
  c.on_solved(0, false, "degenerate", t0);
  EXPECT_FALSE(c.on_round(2, kWall - 1.0, kWall).solve);
  EXPECT_FALSE(c.on_round(3, kWall, kWall).solve);  // repeated
  EXPECT_EQ(c.stats().stale_rounds, 2u);
  EXPECT_TRUE(c.on_round(4, kWall + 0.5, kWall).solve);
  c.on_solved(0, true, "", t0);
  // The last stamp lies an hour ahead of the clock: the clock was set back, the round is taken.
  EXPECT_TRUE(c.on_round(5, kWall - 3600.0, kWall - 3600.0).solve);
  EXPECT_EQ(c.stats().rounds, 5u);
}

TEST(Coordinator, PeriodicRoundsWaitForSettledReadersOrTwoPeriods) {
  Coordinator c(options(10.0), t0);  // no map: the first round a second after start
  EXPECT_FALSE(c.on_tick(t0 + milliseconds(1100), 1, "").send_start);   // only our own reader
  EXPECT_FALSE(c.on_tick(t0 + milliseconds(1200), 2, "").send_start);   // a bridge, just now
  EXPECT_TRUE(c.on_tick(t0 + milliseconds(2300), 2, "").send_start);    // held for a second
  EXPECT_FALSE(c.on_tick(t0 + milliseconds(2400), 2, "").send_start);
  EXPECT_FALSE(c.on_tick(t0 + seconds(12), 2, "").send_start);          // 9.7 s after it
  EXPECT_TRUE(c.on_tick(t0 + milliseconds(12400), 2, "").send_start);
  // Readers that keep changing: after two periods it is sent anyway.
  EXPECT_FALSE(c.on_tick(t0 + seconds(23), 3, "").send_start);
  EXPECT_TRUE(c.on_tick(t0 + milliseconds(32500), 4, "").send_start);

  Coordinator restored(options(10.0), t0);
  restored.map_restored(41, t0);
  EXPECT_EQ(restored.stats().calibration_id, 41u);
  EXPECT_FALSE(restored.on_tick(t0 + seconds(5), 2, "").send_start);  // a whole period
  EXPECT_TRUE(restored.on_tick(t0 + milliseconds(10100), 2, "").send_start);
}

TEST(Coordinator, TheOdometryTriggerAsksForARoundWhenIdleAndNotTooSoon) {
  Coordinator c(options(), t0);
  EXPECT_TRUE(c.on_tick(t0 + seconds(4), 2, "anchor 2 propagated to 0.21 m").send_start);
  EXPECT_EQ(c.stats().odometry_triggers, 1u);
  EXPECT_FALSE(c.on_tick(t0 + seconds(5), 2, "anchor 2 propagated to 0.22 m").send_start);  // < 3 s
  c.on_start(0, 0, t0 + seconds(5));
  EXPECT_FALSE(c.on_tick(t0 + seconds(9), 2, "anchor 2 propagated to 0.25 m").send_start);  // measuring
  EXPECT_EQ(c.stats().odometry_triggers, 1u);
}

}  // namespace
}  // namespace uwb::calibrator_node
