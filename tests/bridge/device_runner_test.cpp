// DeviceRunner and PollLoop over real pseudo-terminals, in real time.
#include "uwb/bridge/device_runner.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <thread>

#include "contract_bytes.hpp"
#include "pty_fixture.hpp"
#include "uwb/bridge/device_settings.hpp"
#include "uwb/bridge/pans_shell_session.hpp"
#include "uwb/bridge/pans_tlv_session.hpp"
#include "uwb/bridge/poll_loop.hpp"
#include "uwb/bridge/tiers_session.hpp"

namespace uwb::bridge {
namespace {

using namespace std::chrono_literals;
using test::Pty;
using test::TempDir;

const std::string kRequest("\x0C\x00", 2);
const std::vector<uint8_t> kReply =
    test::tlv_tag_reply({1000, 2000, 0, 50}, {{0x0001, 3000, 100, {0, 0, 0, 100}}, {0x0002, 4000, 100, {5000, 0, 0, 100}}});

// Collects a runner's events while the loop runs.
struct Harness {
  explicit Harness(std::unique_ptr<DeviceRunner> r) : runner(std::move(r)) { loop.add(*runner); }

  // Runs the loop until pred() or the timeout; true if pred() became true.
  bool run_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    const auto until = Clock::now() + timeout;
    while (Clock::now() < until) {
      loop.run_once(10ms);
      for (auto& e : runner->take_events()) {
        if (auto* b = std::get_if<RangeBatch>(&e)) batches.push_back(*b);
        else if (auto* s = std::get_if<DeviceStatus>(&e)) statuses.push_back(*s);
        else failures.push_back(std::get<RoundFailure>(e));
      }
      if (pred()) return true;
    }
    return false;
  }
  bool state_is(DeviceState s) const { return runner->status().state == s; }

  PollLoop loop;
  std::unique_ptr<DeviceRunner> runner;
  std::vector<RangeBatch> batches;
  std::vector<DeviceStatus> statuses;
  std::vector<RoundFailure> failures;
};

std::unique_ptr<DeviceRunner> tlv_runner(const std::string& path) {
  PansTlvSession::Config c;
  c.id = 0x00AB;
  return std::make_unique<DeviceRunner>(PortSettings{path, 115200}, std::make_unique<PansTlvSession>(c));
}

TEST(DeviceRunner, MissingAtStartThenAppearsAndIsServed) {
  TempDir dir;
  const std::string link = dir.file("tag0");
  Harness h(tlv_runner(link));
  ASSERT_TRUE(h.run_until([&] { return h.state_is(DeviceState::Missing); }, 500ms));
  ASSERT_FALSE(h.statuses.empty());
  EXPECT_EQ(h.statuses.back().state, DeviceState::Missing);
  EXPECT_EQ(h.statuses.back().detail, link + ": No such file or directory");
  EXPECT_EQ(h.statuses.back().summary(), "missing: " + link + ": No such file or directory");

  // Wait long enough for the backoff to reach its 1 s cap, then plug the device in.
  h.run_until([] { return false; }, 2000ms);
  Pty pty;
  test::point_link(link, pty.slave_path());
  const auto plugged = Clock::now();
  ASSERT_TRUE(h.run_until([&] { return h.state_is(DeviceState::Polling); }, 2000ms));
  EXPECT_LT(Clock::now() - plugged, 1100ms);  // recovery within 1 s of the device's return

  EXPECT_EQ(pty.read(500ms, 2), kRequest);
  pty.write(kReply);
  ASSERT_TRUE(h.run_until([&] { return !h.batches.empty(); }, 1000ms));
  ASSERT_EQ(h.batches[0].ranges.size(), 2u);
  EXPECT_EQ(h.batches[0].ranges[0].initiator, 0x00AB);
  EXPECT_FLOAT_EQ(h.batches[0].ranges[1].distance, 4.0f);
  EXPECT_EQ(h.runner->status().opens, 1u);
  EXPECT_GE(h.runner->status().bytes_read, kReply.size());
}

TEST(DeviceRunner, PollsAtTenHertz) {
  Pty pty;
  Harness h(tlv_runner(pty.slave_path()));
  ASSERT_TRUE(h.run_until([&] { return h.state_is(DeviceState::Polling); }, 500ms));
  // Answer every request for about a second, from a thread acting as the device.
  std::atomic<bool> stop{false};
  std::atomic<int> requests{0};
  std::thread device([&] {
    while (!stop) {
      const std::string in = pty.read(50ms, 2);
      if (in == kRequest) {
        ++requests;
        pty.write(kReply);
      }
    }
  });
  h.run_until([] { return false; }, 1050ms);
  stop = true;
  device.join();
  EXPECT_GE(requests.load(), 9);
  EXPECT_LE(requests.load(), 12);
  EXPECT_GE(h.batches.size(), 9u);
}

TEST(DeviceRunner, HangUpThenReturnReopensAndReinitialises) {
  TempDir dir;
  const std::string link = dir.file("tag0");
  auto pty = std::make_unique<Pty>();
  test::point_link(link, pty->slave_path());
  Harness h(tlv_runner(link));
  ASSERT_TRUE(h.run_until([&] { return h.state_is(DeviceState::Polling); }, 500ms));
  EXPECT_EQ(pty->read(500ms, 2), kRequest);

  // Unplug: the emulator closes the master and removes the link.
  pty.reset();
  std::filesystem::remove(link);
  ASSERT_TRUE(h.run_until([&] { return h.state_is(DeviceState::Missing); }, 500ms));
  h.run_until([] { return false; }, 1500ms);  // stays away for a while; the bridge keeps running
  EXPECT_TRUE(h.state_is(DeviceState::Missing));

  // Replug: a new pty behind the same path.
  Pty second;
  test::point_link(link, second.slave_path());
  const auto plugged = Clock::now();
  ASSERT_TRUE(h.run_until([&] { return h.state_is(DeviceState::Polling); }, 2000ms));
  EXPECT_LT(Clock::now() - plugged, 1100ms);
  EXPECT_EQ(second.read(500ms, 2), kRequest);  // the session started over on the new port
  second.write(kReply);
  ASSERT_TRUE(h.run_until([&] { return !h.batches.empty(); }, 1000ms));
  EXPECT_EQ(h.runner->status().opens, 2u);
}

TEST(DeviceRunner, ARepointedLinkIsFollowed) {
  TempDir dir;
  const std::string link = dir.file("tag0");
  Pty a, b;
  test::point_link(link, a.slave_path());
  Harness h(tlv_runner(link));
  ASSERT_TRUE(h.run_until([&] { return h.state_is(DeviceState::Polling); }, 500ms));
  test::point_link(link, b.slave_path());  // the old device stays open but the path moved on
  ASSERT_TRUE(h.run_until([&] { return h.runner->status().opens == 2; }, 2500ms));
  EXPECT_EQ(b.read(500ms, 2), kRequest);
  EXPECT_TRUE(h.state_is(DeviceState::Polling));
}

TEST(DeviceRunner, BusyPortIsReportedAndRetried) {
  Pty pty;
  SerialPort holder;
  ASSERT_TRUE(holder.open(pty.slave_path(), 115200));
  Harness h(tlv_runner(pty.slave_path()));
  ASSERT_TRUE(h.run_until([&] { return h.state_is(DeviceState::Error); }, 500ms));
  EXPECT_EQ(h.runner->status().detail, pty.slave_path() + " is in use by another process");
  holder.close();
  ASSERT_TRUE(h.run_until([&] { return h.state_is(DeviceState::Polling); }, 1500ms));
}

TEST(DeviceRunner, TiersRoundThroughARealPort) {
  Pty pty;
  DeviceSettings s;
  s.port = pty.slave_path();
  s.protocol = Protocol::TiersAutocal;
  s.anchor_ids = {1, 2, 3, 4};
  s.correction = RangeCorrection{1.0, -0.36};
  Harness h(make_runner(s));
  ASSERT_TRUE(h.run_until([&] { return h.state_is(DeviceState::Idle); }, 500ms));
  EXPECT_EQ(h.runner->start_round(Clock::now()), StartResult::Started);
  EXPECT_TRUE(h.state_is(DeviceState::WaitingForRound));
  EXPECT_EQ(pty.read(500ms, 1), "S");
  pty.write("responder becomes initiator and viceversa\r\n" + test::tiers_matrix(test::full_matrix(4)) +
            "Waiting for Start order\r\n");
  ASSERT_TRUE(h.run_until([&] { return !h.batches.empty(); }, 1000ms));
  EXPECT_EQ(h.batches[0].round, 1u);
  EXPECT_TRUE(h.batches[0].requested);
  EXPECT_EQ(h.batches[0].ranges.size(), 12u);
  EXPECT_NEAR(h.batches[0].ranges[0].distance, (100 + 20 + 200) / 100.0 - 0.36, 1e-5);
  EXPECT_TRUE(h.state_is(DeviceState::Idle));
}

TEST(DeviceRunner, LosingTheDeviceMidRoundFailsTheRound) {
  auto pty = std::make_unique<Pty>();
  DeviceSettings s;
  s.port = pty->slave_path();
  s.anchor_ids = {1, 2};
  Harness h(make_runner(s));
  ASSERT_TRUE(h.run_until([&] { return h.state_is(DeviceState::Idle); }, 500ms));
  h.runner->start_round(Clock::now());
  pty.reset();
  ASSERT_TRUE(h.run_until([&] { return !h.failures.empty(); }, 1000ms));
  EXPECT_EQ(h.failures[0].reason, "device disconnected during the round");
  EXPECT_EQ(h.runner->start_round(Clock::now()), StartResult::Held);
}

TEST(DeviceRunner, StatusEventsOnlyOnChange) {
  TempDir dir;
  Harness h(tlv_runner(dir.file("never")));
  h.run_until([] { return false; }, 1500ms);  // several reopen attempts, all "missing"
  ASSERT_EQ(h.statuses.size(), 1u);
  EXPECT_EQ(h.statuses[0].state, DeviceState::Missing);
}

TEST(DeviceRunner, AShellDeviceStuckInTlvModeCanBeSwitchedToTheTlvSession) {
  Pty pty;
  DeviceSettings s;
  s.port = pty.slave_path();
  s.protocol = Protocol::PansShell;
  s.role = DeviceRole::Tag;
  s.id = 0x00AB;
  Harness h(make_runner(s));
  // The device answers every shell entry with 40 01 01 and never shows a prompt.
  std::atomic<bool> stop{false};
  std::thread device([&] {
    while (!stop) {
      const std::string in = pty.read(20ms);
      if (in.find('\r') != std::string::npos) pty.write(std::string("\x40\x01\x01"));
    }
  });
  ASSERT_TRUE(h.run_until([&] { return h.state_is(DeviceState::TlvMode); }, 2000ms));
  stop = true;
  device.join();
  auto& shell = dynamic_cast<PansShellSession&>(h.runner->session());
  EXPECT_TRUE(shell.tlv_mode_detected());

  s.protocol = Protocol::PansTlv;
  h.runner->replace_session(make_session(s), Clock::now());
  EXPECT_TRUE(h.state_is(DeviceState::Polling));
  EXPECT_EQ(h.runner->status().opens, 1u);  // same port, no reopen
  EXPECT_EQ(pty.read(500ms, 2), kRequest);
  pty.write(kReply);
  ASSERT_TRUE(h.run_until([&] { return !h.batches.empty(); }, 1000ms));
  EXPECT_EQ(h.batches[0].ranges[0].initiator, 0x00AB);
}

TEST(DeviceRunner, RejectsBadSettings) {
  EXPECT_THROW(DeviceRunner(PortSettings{"", 115200}, std::make_unique<PansTlvSession>(PansTlvSession::Config{})),
               std::invalid_argument);
  EXPECT_THROW(DeviceRunner(PortSettings{"/dev/x", 1234}, std::make_unique<PansTlvSession>(PansTlvSession::Config{})),
               std::invalid_argument);
  EXPECT_THROW(DeviceRunner(PortSettings{"/dev/x", 115200}, nullptr), std::invalid_argument);
}

TEST(PollLoop, PostRunsOnTheLoopThreadAndWakesIt) {
  PollLoop loop;
  std::atomic<bool> ran{false};
  std::thread::id ran_on;
  std::thread other([&] {
    std::this_thread::sleep_for(50ms);
    loop.post([&] {
      ran_on = std::this_thread::get_id();
      ran = true;
    });
  });
  const auto start = Clock::now();
  while (!ran && Clock::now() - start < 2s) loop.run_once(1s);
  other.join();
  EXPECT_TRUE(ran);
  EXPECT_EQ(ran_on, std::this_thread::get_id());
  EXPECT_LT(Clock::now() - start, 900ms);  // woken, not timed out
}

TEST(PollLoop, SeveralDevicesShareOneThread) {
  Pty a, b;
  PollLoop loop;
  auto ra = tlv_runner(a.slave_path());
  DeviceSettings s;
  s.port = b.slave_path();
  s.anchor_ids = {1, 2};
  auto rb = make_runner(s);
  loop.add(*ra);
  loop.add(*rb);
  for (int k = 0; k < 20; ++k) loop.run_once(10ms);
  EXPECT_EQ(ra->status().state, DeviceState::Polling);
  EXPECT_EQ(rb->status().state, DeviceState::Idle);
  EXPECT_EQ(a.read(200ms, 2), kRequest);
  EXPECT_EQ(rb->start_round(Clock::now()), StartResult::Started);
  EXPECT_EQ(b.read(200ms, 1), "S");
}

}  // namespace
}  // namespace uwb::bridge
