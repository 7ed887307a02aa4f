#include "uwb/bridge/pans_shell_parser.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "contract_bytes.hpp"

namespace uwb::bridge {
namespace {

using test::bytes;
using Kind = ShellEvent::Kind;

// The example line of docs/devices.md, as the firmware prints it.
const std::string kNotesLine =
    "DIST,4,AN0,022E,7.94,8.03,0.00,3.44,AN1,9280,7.95,0.00,0.00,5.68,AN2,DCAE,0.00,8.03,0.00,7.76,"
    "AN3,5431,0.00,0.00,0.00,8.73,POS,6.95,5.37,-1.97,52\r\n";

std::vector<ShellEvent> feed_all(PansShellParser& p, const std::string& s) { return p.feed(bytes(s), s.size()); }

std::vector<ShellEvent> feed_bytewise(PansShellParser& p, const std::string& s) {
  std::vector<ShellEvent> out;
  for (char c : s) {
    auto r = p.feed(reinterpret_cast<const uint8_t*>(&c), 1);
    out.insert(out.end(), r.begin(), r.end());
  }
  return out;
}

bool same(const ShellEvent& a, const ShellEvent& b) {
  if (a.kind != b.kind || a.text != b.text) return false;
  const auto& x = a.update;
  const auto& y = b.update;
  if (x.anchors.size() != y.anchors.size() || x.position.has_value() != y.position.has_value()) return false;
  for (std::size_t k = 0; k < x.anchors.size(); ++k) {
    const auto& p = x.anchors[k];
    const auto& q = y.anchors[k];
    if (p.anchor_id != q.anchor_id || p.x != q.x || p.y != q.y || p.z != q.z || p.distance_m != q.distance_m) return false;
  }
  if (x.position && (x.position->x != y.position->x || x.position->y != y.position->y ||
                     x.position->z != y.position->z || x.position->quality != y.position->quality)) {
    return false;
  }
  return true;
}

TEST(PansShellParser, ParsesTheLineOfTheNotes) {
  PansShellParser p;
  const auto ev = feed_all(p, kNotesLine);
  ASSERT_EQ(ev.size(), 1u);
  ASSERT_EQ(ev[0].kind, Kind::TagUpdate);
  const auto& u = ev[0].update;
  ASSERT_EQ(u.anchors.size(), 4u);
  EXPECT_EQ(u.anchors[0].anchor_id, 0x022E);
  EXPECT_DOUBLE_EQ(u.anchors[0].x, 7.94);
  EXPECT_DOUBLE_EQ(u.anchors[0].y, 8.03);
  EXPECT_DOUBLE_EQ(u.anchors[0].z, 0.0);
  EXPECT_DOUBLE_EQ(u.anchors[0].distance_m, 3.44);
  EXPECT_EQ(u.anchors[1].anchor_id, 0x9280);
  EXPECT_DOUBLE_EQ(u.anchors[1].distance_m, 5.68);
  EXPECT_EQ(u.anchors[2].anchor_id, 0xDCAE);
  EXPECT_DOUBLE_EQ(u.anchors[2].distance_m, 7.76);
  EXPECT_EQ(u.anchors[3].anchor_id, 0x5431);
  EXPECT_DOUBLE_EQ(u.anchors[3].distance_m, 8.73);
  ASSERT_TRUE(u.position);
  EXPECT_DOUBLE_EQ(u.position->x, 6.95);
  EXPECT_DOUBLE_EQ(u.position->y, 5.37);
  EXPECT_DOUBLE_EQ(u.position->z, -1.97);
  EXPECT_EQ(u.position->quality, 52);
  EXPECT_EQ(p.stats().frames_ok, 1u);
}

TEST(PansShellParser, OneToFourAnchorsWithAndWithoutPos) {
  const std::vector<test::AnchorText> all = {
      {0x0001, 0.0, 0.0, 0.0, 3.21}, {0x0002, 10.0, 0.0, 0.3, 7.05}, {0x0003, 0.0, 10.0, 0.0, 6.5}, {0xBEEF, 10.0, 10.0, 1.25, 9.99}};
  for (std::size_t n = 1; n <= 4; ++n) {
    for (bool with_pos : {false, true}) {
      const std::vector<test::AnchorText> anchors(all.begin(), all.begin() + static_cast<long>(n));
      std::optional<test::PosText> pos;
      if (with_pos) pos = test::PosText{2.5, -3.75, 0.0, 100};
      PansShellParser p;
      const auto ev = feed_all(p, test::dist_line(anchors, pos));
      ASSERT_EQ(ev.size(), 1u) << n << with_pos;
      ASSERT_EQ(ev[0].kind, Kind::TagUpdate);
      // Every anchor is there, also the last one when POS is missing (the ROS 1 driver's bug).
      ASSERT_EQ(ev[0].update.anchors.size(), n);
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(ev[0].update.anchors[i].anchor_id, anchors[i].id);
        EXPECT_DOUBLE_EQ(ev[0].update.anchors[i].distance_m, anchors[i].d);
        EXPECT_DOUBLE_EQ(ev[0].update.anchors[i].z, anchors[i].z);
      }
      EXPECT_EQ(ev[0].update.position.has_value(), with_pos);
      if (with_pos) {
        EXPECT_DOUBLE_EQ(ev[0].update.position->y, -3.75);
      }
    }
  }
}

TEST(PansShellParser, InterleavedLineOfTheNotesIsDropped) {
  // Two updates interleaved at a high rate: the count no longer matches n.
  const std::string interleaved =
      "DIST,4,AN0,022E,7.94,8.03,0.00,3.44,AN1,9280,7.95,0.00,0.00,5.68,AN2,DCAE,0.00,8.03,0.00,7.76,"
      "AN3,15BA,0.00,0,AN3,15BA,0.00,0.00,0.00,8.73,POS,6.95,5.37,-1.97,52\r\n";
  PansShellParser p;
  EXPECT_TRUE(feed_all(p, interleaved + kNotesLine).size() == 1u);
  EXPECT_EQ(p.stats().lines_dropped, 1u);
  EXPECT_EQ(p.stats().frames_dropped, 1u);
  EXPECT_EQ(p.stats().frames_ok, 1u);
}

TEST(PansShellParser, BrokenDistLinesAreDroppedAndCounted) {
  const std::vector<std::string> broken = {
      "DIST,4,AN0,022E,7.94,8.03,0.00,3.44,AN1,9280,7.95,0.00,0.00,5.68,AN2,DCAE,0.00,8.03,0.00,7.76\r\n",  // 3 of 4
      "DIST,2,AN0,022E,7.94,8.03,0.00,3.44,AN1,9280,7.95,0.00,0.00,5.68,AN2,DCAE,0.00,8.03,0.00,7.76\r\n",  // 3 for 2
      "DIST,1,AN1,022E,7.94,8.03,0.00,3.44\r\n",           // wrong index
      "DIST,1,AN0,22E,7.94,8.03,0.00,3.44\r\n",            // 3 hex digits
      "DIST,1,AN0,02G1,7.94,8.03,0.00,3.44\r\n",           // not hex
      "DIST,1,AN0,022E,7.94,8.03,0.00,3.4x\r\n",           // junk in a number
      "DIST,1,AN0,022E,7.94,8.03,0.00,\r\n",               // empty number
      "DIST,1,AN0,022E,7.94,8.03,0.00,1e3\r\n",            // exponent
      "DIST,1,AN0,022E,7.94,8.03,0.00,nan\r\n",            // nan
      "DIST,1,AN0,022E,7.94,8.03,0.00,3.44,POS,1.00,2.00,3.00\r\n",      // POS without qf
      "DIST,1,AN0,022E,7.94,8.03,0.00,3.44,POS,1.00,2.00,3.00,101\r\n",  // qf above 100
      "DIST,1,AN0,022E,7.94,8.03,0.00,3.44,PAS,1.00,2.00,3.00,50\r\n",   // not POS
      "DIST,x,AN0,022E,7.94,8.03,0.00,3.44\r\n",           // no count
      "DIST,1,AN0,022E,7.94,8.03,0.00,3.44,\r\n",          // trailing comma
      "DIST,1,AN0,022E,7.94,8.03,0.00,3.\r\n",             // no decimals after '.'
      "DIST,\r\n",
  };
  for (const auto& line : broken) {
    PansShellParser p;
    const auto ev = feed_all(p, line);
    EXPECT_TRUE(ev.empty()) << line;
    EXPECT_EQ(p.stats().lines_dropped, 1u) << line;
    EXPECT_EQ(feed_all(p, kNotesLine).size(), 1u) << line;  // next line is fine
  }
}

TEST(PansShellParser, ZeroAnchorsIsAnEmptyUpdate) {
  PansShellParser p;
  const auto ev = feed_all(p, "DIST,0,POS,1.00,2.00,0.00,0\r\nDIST,0\r\n");
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_TRUE(ev[0].update.anchors.empty());
  EXPECT_TRUE(ev[0].update.position);
  EXPECT_FALSE(ev[1].update.position);
}

TEST(PansShellParser, PromptEchoInfoAndTlvReply) {
  PansShellParser p;
  const std::string text = std::string("\x40\x01\x01") +                 // TLV mode answers the first \r
                           "\r\n\r\nDWM1001 TWR Real Time Location System\r\n\r\ndwm> " +
                           "lec\r\n" +                                      // the echo, after the prompt
                           "dwm> " + kNotesLine +                          // the stream starts after a prompt
                           "[000044.950 INF] button pressed\r\n" + kNotesLine;
  const auto ev = feed_all(p, text);
  std::vector<Kind> kinds;
  for (const auto& e : ev) kinds.push_back(e.kind);
  const std::vector<Kind> want = {Kind::TlvModeReply, Kind::TextLine, Kind::Prompt, Kind::EchoLine,
                                  Kind::Prompt, Kind::TagUpdate, Kind::InfoLine, Kind::TagUpdate};
  EXPECT_EQ(kinds, want);
  EXPECT_EQ(ev[1].text, "DWM1001 TWR Real Time Location System");
  EXPECT_EQ(ev[3].text, "lec");
  EXPECT_EQ(ev[6].text, "[000044.950 INF] button pressed");
  EXPECT_EQ(p.stats().lines_dropped, 0u);
}

TEST(PansShellParser, BarePromptIsSeenWithoutANewline) {
  PansShellParser p;
  auto ev = feed_all(p, "dwm> ");
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, Kind::Prompt);
  ev = feed_all(p, "\rdwm> ");  // "\r" then the prompt, no "\n"
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, Kind::Prompt);
  ev = feed_all(p, "xdwm> ");  // not at a line start
  EXPECT_TRUE(ev.empty());
}

TEST(PansShellParser, TlvRepliesAmidTextAreTakenOut) {
  PansShellParser p;
  const auto ev = feed_all(p, std::string("\x40\x01\x01\x40\x01\x01") + "hello\x40\x01\x01 world\r\n");
  ASSERT_EQ(ev.size(), 4u);
  EXPECT_EQ(ev[0].kind, Kind::TlvModeReply);
  EXPECT_EQ(ev[1].kind, Kind::TlvModeReply);
  EXPECT_EQ(ev[2].kind, Kind::TlvModeReply);
  EXPECT_EQ(ev[3].kind, Kind::TextLine);
  EXPECT_EQ(ev[3].text, "hello world");
}

TEST(PansShellParser, BinaryLinesAreDropped) {
  PansShellParser p;
  EXPECT_TRUE(feed_all(p, std::string("DIST,1\x00\xff\x13garbage\r\n", 18)).empty());
  EXPECT_EQ(p.stats().lines_dropped, 1u);
}

TEST(PansShellParser, AnyChunkingGivesTheSameEvents) {
  std::string text = "\x40\x01\x01\r\nDWM1001\r\ndwm> lec\r\ndwm> ";
  for (int k = 0; k < 20; ++k) {
    text += kNotesLine;
    if (k % 3 == 0) text += "DIST,4,AN0,022E,7.94,8.03,0.00,3.44,AN1,9280,7.95,0.00,0,AN1\r\n";
    if (k % 5 == 0) text += "[000044.950 INF] x\r\n";
  }
  text += std::string(3000, 'z') + "\r\n" + kNotesLine;
  PansShellParser whole;
  const auto a = feed_all(whole, text);
  PansShellParser single;
  const auto b = feed_bytewise(single, text);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_TRUE(same(a[k], b[k])) << k;
  std::mt19937 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    PansShellParser chunked;
    std::vector<ShellEvent> c;
    for (std::size_t pos = 0; pos < text.size();) {
      const std::size_t len = std::min<std::size_t>(text.size() - pos, 1 + rng() % 64);
      auto r = chunked.feed(bytes(text) + pos, len);
      c.insert(c.end(), r.begin(), r.end());
      pos += len;
    }
    ASSERT_EQ(c.size(), a.size());
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_TRUE(same(a[k], c[k]));
    EXPECT_EQ(chunked.stats().lines_dropped, whole.stats().lines_dropped);
    EXPECT_EQ(chunked.stats().bytes_dropped, whole.stats().bytes_dropped);
  }
  EXPECT_EQ(whole.stats().frames_ok, 21u);
  EXPECT_EQ(whole.stats().lines_dropped, 7u + 1u);
}

TEST(PansShellParser, OverLongLineIsDroppedWithBoundedMemory) {
  PansShellParser p;
  const std::string flood = "DIST,4," + std::string(200000, '1');
  EXPECT_TRUE(feed_all(p, flood).empty());
  EXPECT_LE(p.buffered_bytes(), PansShellParser::kMaxLine + 1);
  EXPECT_TRUE(feed_all(p, "\r\n").empty());
  EXPECT_EQ(p.stats().lines_dropped, 1u);
  EXPECT_EQ(p.stats().bytes_dropped, flood.size() + 1);
  EXPECT_EQ(feed_all(p, kNotesLine).size(), 1u);
}

}  // namespace
}  // namespace uwb::bridge
