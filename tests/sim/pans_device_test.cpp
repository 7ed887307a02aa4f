// The PANS firmware emulation, driven with fake time: TLV mode, shell entry, the lec stream.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "recording_sink.hpp"
#include "uwb/sim/pans_device.hpp"

namespace uwb::sim {
namespace {

using testing::crlf_lines;
using testing::RecordingSink;

const std::string kTlvError("\x40\x01\x01", 3);

WorldConfig world_with(int anchors) {
  WorldConfig c;
  c.area.min = Eigen::Vector3d(-10, -10, 0);
  c.area.max = Eigen::Vector3d(20, 20, 3);
  for (int i = 0; i < anchors; ++i) {
    EntityConfig a;
    a.id = static_cast<uint16_t>(0x100 + i);
    const double ang = 2.0 * M_PI * i / anchors;
    a.position = Eigen::Vector3d(4 + 4 * std::cos(ang), 3 + 3 * std::sin(ang), 0.3 + 0.4 * (i % 2));
    c.anchors.push_back(a);
  }
  EntityConfig t;
  t.id = 0x1A01;
  t.position = Eigen::Vector3d(5.0, 3.5, 1.0);
  c.tags.push_back(t);
  c.anchor_ranging.sigma = 0.0;
  c.tag_ranging.sigma = 0.0;
  c.tag_ranging.quantum = 0.001;
  return c;
}

struct Fixture {
  explicit Fixture(int anchors = 4, config::Role role = config::Role::Tag, PansSettings s = {})
      : world(world_with(anchors)),
        dev(out, world, role, role == config::Role::Tag ? 0x1A01 : 0x100, 0, s, world.anchor_positions()) {
    dev.boot(t);
  }
  void send(std::string_view bytes, double advance_s = 0.0) {
    t += from_seconds(advance_s);
    dev.receive(bytes, t);
  }
  // Runs the device's timers up to `seconds` later.
  void run(double seconds) {
    const TimePoint end = t + from_seconds(seconds);
    while (auto next = dev.next_deadline()) {
      if (*next > end) break;
      t = std::max(t, *next);
      dev.tick(t);
    }
    t = end;
  }
  RecordingSink out;
  World world;
  TimePoint t{};
  PansDevice dev;
};

TEST(PansDevice, BootsInTlvModeAndAnswersShellTextWithAnError) {
  Fixture f;
  EXPECT_EQ(f.out.bytes, "");  // nothing at boot
  f.send("lec\r");
  EXPECT_EQ(f.out.bytes, "");  // an incomplete frame waits for the UART to go idle
  f.run(0.01);
  EXPECT_EQ(f.out.take(), kTlvError);
  EXPECT_FALSE(f.dev.in_shell());
}

TEST(PansDevice, TwoEntersWithinASecondOpenTheShell) {
  Fixture f;
  f.send("\r\r");
  EXPECT_TRUE(f.dev.in_shell());
  EXPECT_NE(f.out.bytes.find("DWM1001"), std::string::npos);
  EXPECT_EQ(f.out.bytes.substr(f.out.bytes.size() - 5), "dwm> ");

  Fixture g;
  g.send("\r");
  g.run(0.5);
  EXPECT_FALSE(g.dev.in_shell());
  g.send("\r", 0.4);
  EXPECT_TRUE(g.dev.in_shell());

  Fixture h;
  h.send("\r");
  h.send("\r", 1.2);  // too slow: this one only starts a new attempt
  EXPECT_FALSE(h.dev.in_shell());
  h.send("\r", 0.3);
  EXPECT_TRUE(h.dev.in_shell());
}

TEST(PansDevice, CommandsAreEchoedAndLecStreamsAtTenHertz) {
  Fixture f;
  f.send("\r\r");
  f.out.take();
  f.send("lec\r");
  EXPECT_EQ(f.out.take(), "lec\r\ndwm> ");
  EXPECT_TRUE(f.dev.streaming());
  f.run(1.0 + 1e-6);
  const std::vector<std::string> lines = crlf_lines(f.out.take());
  ASSERT_EQ(lines.size(), 10u);
  for (const std::string& l : lines) {
    ASSERT_EQ(l.rfind("DIST,4,AN0,0100,", 0), 0u) << l;
    // Every distance equals the world's to the two printed decimals.
    for (std::size_t a = 0; a < 4; ++a) {
      const std::string key = "AN" + std::to_string(a) + ",";
      const std::size_t at = l.find(key);
      ASSERT_NE(at, std::string::npos);
      std::size_t pos = at + key.size();
      for (int skip = 0; skip < 4; ++skip) pos = l.find(',', pos) + 1;  // id, x, y, z
      const double d = std::stod(l.substr(pos));
      EXPECT_NEAR(d, f.world.true_tag_distance(0, a), 0.0061) << l;
    }
    EXPECT_NE(l.find(",POS,"), std::string::npos);
  }
  f.send("lec\r");  // toggles it off
  EXPECT_FALSE(f.dev.streaming());
  f.out.take();
  f.run(0.5);
  EXPECT_EQ(f.out.bytes, "");
}

TEST(PansDevice, QuitAndResetLeaveTheShell) {
  Fixture f;
  f.send("\r\r");
  f.send("lec\r");
  f.send("quit\r");
  EXPECT_FALSE(f.dev.in_shell());
  EXPECT_FALSE(f.dev.streaming());
  f.send("\r\r", 0.1);
  EXPECT_TRUE(f.dev.in_shell());
  f.send("reset\r");
  EXPECT_FALSE(f.dev.in_shell());
  f.out.take();
  f.send("lec\r", 0.1);  // back in TLV mode: the shell must be entered again
  f.run(0.01);
  EXPECT_EQ(f.out.take(), kTlvError);
}

TEST(PansDevice, LocGetOnATag) {
  Fixture f;
  f.send(std::string("\x0C\x00", 2));
  const std::string r = f.out.take();
  ASSERT_GE(r.size(), 3u + 15u + 3u);
  EXPECT_EQ(r.substr(0, 3), std::string("\x40\x01\x00", 3));
  EXPECT_EQ(r.substr(3, 2), "\x41\x0D");
  EXPECT_EQ(static_cast<uint8_t>(r[18]), 0x49);
  const auto cnt = static_cast<uint8_t>(r[20]);
  ASSERT_EQ(cnt, 4);
  ASSERT_EQ(r.size(), 21u + 20u * cnt);
  for (std::size_t k = 0; k < cnt; ++k) {
    const char* e = r.data() + 21 + 20 * k;
    uint16_t addr;
    uint32_t mm;
    std::memcpy(&addr, e, 2);
    std::memcpy(&mm, e + 2, 4);
    EXPECT_EQ(addr, 0x100 + k);
    EXPECT_NEAR(mm / 1000.0, f.world.true_tag_distance(0, k), 0.0015);
  }
}

TEST(PansDevice, LocGetOnAnAnchorListsItsNeighbours) {
  Fixture f(4, config::Role::Anchor);
  f.send(std::string("\x0C\x00", 2));
  const std::string r = f.out.take();
  ASSERT_GE(r.size(), 21u);
  EXPECT_EQ(static_cast<uint8_t>(r[18]), 0x48);
  const auto cnt = static_cast<uint8_t>(r[20]);
  ASSERT_EQ(cnt, 3);
  ASSERT_EQ(r.size(), 21u + 13u * cnt);
  uint64_t addr;
  uint32_t mm;
  std::memcpy(&addr, r.data() + 21, 8);
  std::memcpy(&mm, r.data() + 29, 4);
  EXPECT_EQ(addr, 0x101u);
  EXPECT_NEAR(mm / 1000.0, f.world.true_anchor_distance(0, 1), 0.0101);
}

TEST(PansDevice, UnknownRequestsAndBrokenFramesGetError1) {
  Fixture f;
  f.send(std::string("\x15\x00", 2));  // a request this emulator does not implement
  EXPECT_EQ(f.out.take(), kTlvError);
  f.send(std::string("\x0C\x05\x01", 3));  // length 5, one byte: broken once idle
  f.run(0.01);
  EXPECT_EQ(f.out.take(), kTlvError);
  f.send(std::string("\x0C\x00", 2));  // and the next request works
  EXPECT_EQ(f.out.take().substr(0, 3), std::string("\x40\x01\x00", 3));
}

TEST(PansDevice, AtMostFourNearestAnchors) {
  Fixture f(7);
  f.send("\r\r");
  f.send("lec\r");
  f.out.take();
  f.run(0.1 + 1e-6);
  const std::vector<std::string> lines = crlf_lines(f.out.take());
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("DIST,4,", 0), 0u);
  std::vector<double> d;
  for (std::size_t a = 0; a < 7; ++a) d.push_back(f.world.true_tag_distance(0, a));
  std::vector<double> sorted = d;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t a = 0; a < 7; ++a) {
    const bool listed = lines[0].find("," + format_id4(static_cast<uint16_t>(0x100 + a)) + ",") != std::string::npos;
    EXPECT_EQ(listed, d[a] <= sorted[3]) << a;
  }
}

TEST(PansDevice, StuckInTlvIgnoresShellEntry) {
  Fixture f;
  f.dev.set_stuck_in_tlv(true);
  f.send("\r\r");
  EXPECT_FALSE(f.dev.in_shell());
  EXPECT_EQ(f.out.take(), kTlvError);
  f.dev.set_stuck_in_tlv(false);
  f.send("\r\r", 0.1);
  EXPECT_TRUE(f.dev.in_shell());
}

TEST(PansDevice, AursChangesTheRate) {
  Fixture f;
  f.send("\r\r");
  f.send("aurs 5 5\r");
  f.send("lec\r");
  f.out.take();
  f.run(2.0 + 1e-6);
  EXPECT_EQ(crlf_lines(f.out.take()).size(), 4u);  // every 0.5 s
}

}  // namespace
}  // namespace uwb::sim
