// PANS output formats: shell stream lines and TLV replies, byte for byte; the PANS fix.
#include <gtest/gtest.h>

#include "uwb/sim/pans_format.hpp"
#include "uwb/sim/pans_position.hpp"

namespace uwb::sim {
namespace {

std::vector<PansAnchorRange> notes_example() {
  // The four anchors of the lec example in docs/devices.md.
  return {{0x022E, {7.94, 8.03, 0.00}, 3.44},
          {0x9280, {7.95, 0.00, 0.00}, 5.68},
          {0xDCAE, {0.00, 8.03, 0.00}, 7.76},
          {0x5431, {0.00, 0.00, 0.00}, 8.73}};
}

TEST(PansFormat, LecLineAsTheFirmwarePrintsIt) {
  PansFix fix{true, {6.95, 5.37, -1.97}, 52};
  EXPECT_EQ(format_lec(notes_example(), fix),
            "DIST,4,AN0,022E,7.94,8.03,0.00,3.44,AN1,9280,7.95,0.00,0.00,5.68,AN2,DCAE,0.00,8.03,0.00,"
            "7.76,AN3,5431,0.00,0.00,0.00,8.73,POS,6.95,5.37,-1.97,52");
  EXPECT_EQ(format_lec({}, PansFix{}), "DIST,0");
  EXPECT_EQ(format_lep(fix), "POS,6.95,5.37,-1.97,52");
  EXPECT_EQ(format_les({notes_example()[0]}, fix, 3082), "022E[7.94,8.03,0.00]=3.44 le_us=3082 est[6.95,5.37,-1.97,52]");
}

TEST(PansFormat, NumbersAndIds) {
  EXPECT_EQ(format_id4(0x1a01), "1A01");
  EXPECT_EQ(format_id4(7), "0007");
  EXPECT_EQ(format_metres(-0.001), "0.00");
  EXPECT_EQ(format_metres(3.456), "3.46");
  EXPECT_EQ(format_metres(-2.0), "-2.00");
}

TEST(PansTlv, StatusAndPosition) {
  EXPECT_EQ(tlv_status(0), std::string("\x40\x01\x00", 3));
  EXPECT_EQ(tlv_status(1), std::string("\x40\x01\x01", 3));
  const std::string p = tlv_position({1.0, -0.002, 258.0}, 77);
  ASSERT_EQ(p.size(), 15u);
  EXPECT_EQ(p.substr(0, 2), "\x41\x0D");
  EXPECT_EQ(p.substr(2, 4), std::string("\xE8\x03\x00\x00", 4));  // 1000 mm
  EXPECT_EQ(p.substr(6, 4), std::string("\xFE\xFF\xFF\xFF", 4));  // -2 mm
  EXPECT_EQ(p.substr(10, 4), std::string("\xD0\xEF\x03\x00", 4)); // 258000 mm
  EXPECT_EQ(static_cast<uint8_t>(p[14]), 77);
}

TEST(PansTlv, TagDistancesLayout) {
  const std::string s = tlv_tag_distances({{0x1234, {1.0, 2.0, 0.5}, 3.21}});
  ASSERT_EQ(s.size(), 3u + 20u);
  EXPECT_EQ(static_cast<uint8_t>(s[0]), 0x49);
  EXPECT_EQ(static_cast<uint8_t>(s[1]), 21);
  EXPECT_EQ(static_cast<uint8_t>(s[2]), 1);
  EXPECT_EQ(s.substr(3, 2), "\x34\x12");
  EXPECT_EQ(s.substr(5, 4), std::string("\x8A\x0C\x00\x00", 4));  // 3210 mm
  EXPECT_EQ(static_cast<uint8_t>(s[9]), 100);
  EXPECT_EQ(s.substr(10, 4), std::string("\xE8\x03\x00\x00", 4));
  EXPECT_EQ(s.substr(14, 4), std::string("\xD0\x07\x00\x00", 4));
  EXPECT_EQ(s.substr(18, 4), std::string("\xF4\x01\x00\x00", 4));
  EXPECT_EQ(static_cast<uint8_t>(s[22]), 100);
  // Never more than fits a 255-byte value.
  std::vector<PansAnchorRange> many(20, PansAnchorRange{1, {0, 0, 0}, 1.0});
  const std::string big = tlv_tag_distances(many);
  EXPECT_EQ(static_cast<uint8_t>(big[2]), kTlvMaxTagDistances);
  EXPECT_EQ(big.size(), 2u + static_cast<uint8_t>(big[1]));
}

TEST(PansTlv, AnchorDistancesLayout) {
  const std::string s = tlv_anchor_distances({{0x0000000000000102ULL, 1.5, 90}});
  ASSERT_EQ(s.size(), 3u + 13u);
  EXPECT_EQ(static_cast<uint8_t>(s[0]), 0x48);
  EXPECT_EQ(static_cast<uint8_t>(s[1]), 14);
  EXPECT_EQ(static_cast<uint8_t>(s[2]), 1);
  EXPECT_EQ(s.substr(3, 8), std::string("\x02\x01\x00\x00\x00\x00\x00\x00", 8));
  EXPECT_EQ(s.substr(11, 4), std::string("\xDC\x05\x00\x00", 4));
  EXPECT_EQ(static_cast<uint8_t>(s[15]), 90);
}

TEST(PansPosition, ConvergesWithExactRanges) {
  const Eigen::Vector3d truth(3.0, 2.0, 1.2);
  std::vector<PansAnchorRange> r;
  const Eigen::Vector3d a[4] = {{0, 0, 0}, {8, 0, 0.5}, {8, 6, 2.5}, {0, 6, 0}};
  for (int i = 0; i < 4; ++i) r.push_back({static_cast<uint16_t>(i), a[i], (truth - a[i]).norm()});
  const PansFix f = estimate_pans_position(r, Eigen::Vector3d(4, 3, 0.5));
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR((f.position - truth).norm(), 0.0, 1e-4);
  EXPECT_GE(f.quality, 99);
  r.pop_back();
  EXPECT_EQ(estimate_pans_position(r, Eigen::Vector3d(4, 3, 0.5)).quality, 50);
  r.pop_back();
  EXPECT_FALSE(estimate_pans_position(r, Eigen::Vector3d(4, 3, 0.5)).valid);
}

TEST(PansPosition, QualityZeroWhenRangesDisagree) {
  std::vector<PansAnchorRange> r = {{1, {0, 0, 0}, 1.0}, {2, {8, 0, 0}, 1.0}, {3, {8, 6, 0}, 1.0}, {4, {0, 6, 0}, 1.0}};
  EXPECT_EQ(estimate_pans_position(r, Eigen::Vector3d(4, 3, 0)).quality, 0);
}

}  // namespace
}  // namespace uwb::sim
