#include "uwb/bridge/tiers_parser.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "contract_bytes.hpp"

namespace uwb::bridge {
namespace {

using test::bytes;
using test::Cm;

std::vector<TiersRound> feed_all(TiersParser& p, const std::string& s) { return p.feed(bytes(s), s.size()); }

std::vector<TiersRound> feed_bytewise(TiersParser& p, const std::string& s) {
  std::vector<TiersRound> out;
  for (char c : s) {
    const auto r = p.feed(reinterpret_cast<const uint8_t*>(&c), 1);
    out.insert(out.end(), r.begin(), r.end());
  }
  return out;
}

bool same(const TiersRound& a, const TiersRound& b) {
  if (a.n != b.n || a.cells.size() != b.cells.size()) return false;
  for (std::size_t k = 0; k < a.cells.size(); ++k) {
    const auto& x = a.cells[k];
    const auto& y = b.cells[k];
    if (x.has_value() != y.has_value()) return false;
    if (x && (x->distance_cm != y->distance_cm || x->sd_cm != y->sd_cm)) return false;
  }
  return true;
}

void expect_matches(const TiersRound& r, const test::Matrix& m) {
  ASSERT_EQ(r.n, m.size());
  for (std::size_t i = 0; i < r.n; ++i) {
    for (std::size_t j = 0; j < r.n; ++j) {
      const auto& cell = r.at(i, j);
      if (i == j || !m[i][j]) {
        EXPECT_FALSE(cell.has_value()) << i << "," << j;
        continue;
      }
      ASSERT_TRUE(cell.has_value()) << i << "," << j;
      EXPECT_EQ(cell->distance_cm, m[i][j]->mean) << i << "," << j;
      if (m[i][j]->sd) {
        ASSERT_TRUE(cell->sd_cm.has_value());
        EXPECT_EQ(*cell->sd_cm, *m[i][j]->sd);
      } else {
        EXPECT_FALSE(cell->sd_cm.has_value());
      }
    }
  }
}

TEST(TiersParser, ParsesTheFourAnchorMatrixOfTheFirmware) {
  // A real-looking round: banner, role changes, the matrix, the prompt for the next round.
  test::Matrix m(4, std::vector<std::optional<Cm>>(4));
  m[0][1] = Cm{1000, 3};  // 10.00 m → "3 , 232"
  m[0][2] = Cm{1414, 4};
  m[0][3] = Cm{1003, 2};
  m[1][0] = Cm{998, 3};
  m[1][2] = Cm{1001, 5};
  m[1][3] = Cm{1415, 3};
  m[2][0] = Cm{1412, 2};
  m[2][1] = Cm{999, 0};
  m[2][3] = Cm{1000, 4};
  m[3][0] = Cm{1002, 3};
  m[3][1] = Cm{1416, 6};
  m[3][2] = Cm{997, 1};
  const std::string text = "Singled Sided Two Way Ranging INIT\r\nWaiting for Start order\r\n"
                           "responder becomes initiator and viceversa\r\n"
                           "responder becomes initiator and viceversa\r\n" +
                           test::tiers_matrix(m) + "Waiting for Start order\r\n";
  TiersParser p(4);
  const auto rounds = feed_all(p, text);
  ASSERT_EQ(rounds.size(), 1u);
  expect_matches(rounds[0], m);
  EXPECT_EQ(p.stats().frames_ok, 1u);
  EXPECT_EQ(p.stats().frames_dropped, 0u);
  EXPECT_EQ(p.stats().lines_dropped, 0u);
  EXPECT_EQ(p.stats().lines_ignored, 5u);
  EXPECT_EQ(p.stats().bytes_dropped, 0u);
}

TEST(TiersParser, ReadsTheExactBytesOfTheContract) {
  // Two anchors written by hand: 3*256+232 = 1000 cm, SD 0*256+3 = 3 cm.
  const std::string text =
      "0 , 0 , 0 , 0 , 3 , 232 , 0 , 3 , \r\n 3 , 230 , 255 , 255 , 0 , 0 , 0 , 0 , \r\n \r\n ";
  TiersParser p(2);
  const auto rounds = feed_all(p, text);
  ASSERT_EQ(rounds.size(), 1u);
  ASSERT_TRUE(rounds[0].at(0, 1));
  EXPECT_EQ(rounds[0].at(0, 1)->distance_cm, 1000);
  EXPECT_EQ(rounds[0].at(0, 1)->sd_cm, std::optional<uint16_t>(3));
  ASSERT_TRUE(rounds[0].at(1, 0));
  EXPECT_EQ(rounds[0].at(1, 0)->distance_cm, 998);
  EXPECT_FALSE(rounds[0].at(1, 0)->sd_cm.has_value());  // SD 255 , 255: unknown
}

TEST(TiersParser, MissingPairsAreNoMeasurement) {
  auto m = test::full_matrix(3);
  m[0][2].reset();
  m[2][1].reset();
  m[1][0]->sd.reset();
  TiersParser p(3);
  const auto rounds = feed_all(p, test::tiers_matrix(m));
  ASSERT_EQ(rounds.size(), 1u);
  expect_matches(rounds[0], m);
}

TEST(TiersParser, OneToSixAnchors) {
  for (std::size_t n = 1; n <= 6; ++n) {
    TiersParser p(n);
    const auto m = test::full_matrix(n);
    const auto rounds = feed_all(p, test::tiers_matrix(m));
    ASSERT_EQ(rounds.size(), 1u) << n;
    expect_matches(rounds[0], m);
  }
}

TEST(TiersParser, AnyChunkingGivesTheSameRounds) {
  const auto m = test::full_matrix(4);
  std::string text = "Singled Sided Two Way Ranging INIT\r\n";
  for (int k = 0; k < 3; ++k) text += test::tiers_matrix(m) + "Waiting for Start order\r\n";
  text += "0 , 0 , 12 , \r\n \r\n ";  // a broken one
  text += test::tiers_matrix(m);

  TiersParser whole(4);
  const auto a = feed_all(whole, text);
  ASSERT_EQ(a.size(), 4u);
  TiersParser single(4);
  const auto b = feed_bytewise(single, text);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_TRUE(same(a[k], b[k]));

  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    TiersParser chunked(4);
    std::vector<TiersRound> c;
    for (std::size_t pos = 0; pos < text.size();) {
      const std::size_t len = std::min<std::size_t>(text.size() - pos, 1 + rng() % 40);
      const auto r = chunked.feed(bytes(text) + pos, len);
      c.insert(c.end(), r.begin(), r.end());
      pos += len;
    }
    ASSERT_EQ(c.size(), a.size());
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_TRUE(same(a[k], c[k]));
    EXPECT_EQ(chunked.stats().frames_dropped, whole.stats().frames_dropped);
    EXPECT_EQ(chunked.stats().lines_dropped, whole.stats().lines_dropped);
  }
  EXPECT_EQ(whole.stats().frames_dropped, 1u);
  EXPECT_EQ(single.stats().frames_dropped, 1u);
}

TEST(TiersParser, TruncatedMatrixIsDroppedAndCounted) {
  const auto m = test::full_matrix(4);
  std::string text = test::tiers_matrix(m);
  // Remove the last row: 3 rows, then the terminator.
  const std::size_t third_row_end = [&] {
    std::size_t pos = 0;
    for (int k = 0; k < 3; ++k) pos = text.find("\r\n ", pos) + 3;
    return pos;
  }();
  const std::string truncated = text.substr(0, third_row_end) + "\r\n ";
  TiersParser p(4);
  EXPECT_TRUE(feed_all(p, truncated).empty());
  EXPECT_EQ(p.stats().frames_dropped, 1u);
  // The parser recovers: the next whole matrix is parsed.
  const auto rounds = feed_all(p, text);
  ASSERT_EQ(rounds.size(), 1u);
  expect_matches(rounds[0], m);
}

TEST(TiersParser, MatrixCutByTextIsDropped) {
  const auto m = test::full_matrix(3);
  std::string text = test::tiers_matrix(m);
  text = text.substr(0, text.size() - 3) + "Waiting for Start order\r\n";  // terminator lost
  TiersParser p(3);
  EXPECT_TRUE(feed_all(p, text).empty());
  EXPECT_EQ(p.stats().frames_dropped, 1u);
}

TEST(TiersParser, WrongValueCountIsDropped) {
  TiersParser p(2);
  // First row has 7 values instead of 8.
  const std::string text = "0 , 0 , 0 , 0 , 3 , 232 , 0 , \r\n 3 , 230 , 0 , 1 , 0 , 0 , 0 , 0 , \r\n \r\n ";
  EXPECT_TRUE(feed_all(p, text).empty());
  EXPECT_EQ(p.stats().frames_dropped, 1u);
  EXPECT_EQ(p.stats().lines_dropped, 2u);  // the bad row, and the good one of the broken matrix
}

TEST(TiersParser, MatrixOfAnotherSizeIsDropped) {
  TiersParser p(4);
  EXPECT_TRUE(feed_all(p, test::tiers_matrix(test::full_matrix(3))).empty());
  EXPECT_TRUE(feed_all(p, test::tiers_matrix(test::full_matrix(5))).empty());
  EXPECT_EQ(p.stats().frames_dropped, 2u);
  EXPECT_EQ(p.stats().frames_ok, 0u);
}

TEST(TiersParser, ValueAbove255IsDropped) {
  TiersParser p(2);
  const std::string text = "0 , 0 , 0 , 0 , 3 , 256 , 0 , 3 , \r\n 3 , 230 , 0 , 1 , 0 , 0 , 0 , 0 , \r\n \r\n ";
  EXPECT_TRUE(feed_all(p, text).empty());
  EXPECT_EQ(p.stats().frames_dropped, 1u);
}

TEST(TiersParser, JunkInsideARowIsDropped) {
  const std::string good = test::tiers_matrix(test::full_matrix(2));
  for (const std::string bad_row : {"0 , 0 , 0 , 0 , 3 , 2x2 , 0 , 3 , ", "0 , 0 , 0 , 0 , 3 , -1 , 0 , 3 , ",
                                    "0 , 0 , 0 , 0 , 3 , , 0 , 3 , ", "0 , 0 , 0 , 0 , 3 , 232 , 0 , 3",
                                    "0 , 0 , 0 , 0 , 3 , 232 , 0 , 3 , 7", "0 , 0 , 0 , 0 , 3 , 0232 , 0 , 3 , ",
                                    "0 , 0 , 1 , 0 , 3 , 232 , 0 , 3 , "}) {  // last: SD on the diagonal
    TiersParser p(2);
    const std::string text = bad_row + std::string("\r\n 3 , 230 , 0 , 1 , 0 , 0 , 0 , 0 , \r\n \r\n ");
    EXPECT_TRUE(feed_all(p, text).empty()) << bad_row;
    EXPECT_EQ(p.stats().frames_dropped, 1u) << bad_row;
    EXPECT_EQ(feed_all(p, good).size(), 1u) << bad_row;  // and it recovers
  }
}

TEST(TiersParser, NonZeroDiagonalIsDropped) {
  TiersParser p(2);
  const std::string text = "0 , 5 , 0 , 0 , 3 , 232 , 0 , 3 , \r\n 3 , 230 , 0 , 1 , 0 , 0 , 0 , 0 , \r\n \r\n ";
  EXPECT_TRUE(feed_all(p, text).empty());
  EXPECT_EQ(p.stats().frames_dropped, 1u);
}

TEST(TiersParser, ExtraRowsAreDropped) {
  TiersParser p(2);
  std::string text = test::tiers_matrix(test::full_matrix(2));
  text.insert(text.size() - 3, "0 , 0 , 0 , 0 , 3 , 232 , 0 , 3 , \r\n ");
  EXPECT_TRUE(feed_all(p, text).empty());
  EXPECT_EQ(p.stats().frames_dropped, 1u);
}

TEST(TiersParser, UnknownTextOutsideAMatrixIsCountedNotFatal) {
  TiersParser p(2);
  const std::string text = "\x01\x02garbage\r\n" + test::tiers_matrix(test::full_matrix(2));
  EXPECT_EQ(feed_all(p, text).size(), 1u);
  EXPECT_EQ(p.stats().lines_dropped, 1u);
  EXPECT_EQ(p.stats().frames_dropped, 0u);
}

TEST(TiersParser, OverLongInputIsDroppedWithBoundedMemory) {
  TiersParser p(4);
  std::string flood(100000, '7');  // digits, no newline
  feed_all(p, flood);
  EXPECT_LE(p.buffered_bytes(), 1025u);
  feed_all(p, "\r\n");
  EXPECT_EQ(p.stats().lines_dropped, 1u);
  EXPECT_EQ(p.stats().bytes_dropped, flood.size() + 1);  // the flood and its '\r'
  const auto m = test::full_matrix(4);
  const auto rounds = feed_all(p, test::tiers_matrix(m));
  ASSERT_EQ(rounds.size(), 1u);
  expect_matches(rounds[0], m);
}

TEST(TiersParser, OverLongLineInsideAMatrixDropsIt) {
  TiersParser p(2);
  std::string text = test::tiers_matrix(test::full_matrix(2));
  text.insert(text.find("\r\n") + 3, std::string(5000, ' ') + "1 , ");
  EXPECT_TRUE(feed_all(p, text).empty());
  EXPECT_EQ(p.stats().frames_dropped, 1u);
}

TEST(TiersParser, ResetForgetsAHalfMatrix) {
  TiersParser p(2);
  const std::string text = test::tiers_matrix(test::full_matrix(2));
  feed_all(p, text.substr(0, text.size() / 2));
  p.reset();
  EXPECT_EQ(p.stats().frames_dropped, 1u);
  EXPECT_TRUE(feed_all(p, text.substr(text.size() / 2)).empty());
  EXPECT_EQ(feed_all(p, text).size(), 1u);
}

TEST(TiersParser, RejectsImpossibleAnchorCounts) {
  EXPECT_THROW(TiersParser(0), std::invalid_argument);
  EXPECT_THROW(TiersParser(TiersParser::kMaxAnchors + 1), std::invalid_argument);
  EXPECT_NO_THROW(TiersParser(TiersParser::kMaxAnchors));
}

TEST(TiersParser, LargestDeploymentFitsTheLineCap) {
  const std::size_t n = 40;
  auto m = test::full_matrix(n);
  for (auto& row : m)
    for (auto& c : row)
      if (c) c = Cm{65534, 65534};  // the widest values: "255 , 254 , "
  TiersParser p(n);
  const auto rounds = feed_all(p, test::tiers_matrix(m));
  ASSERT_EQ(rounds.size(), 1u);
  expect_matches(rounds[0], m);
}

}  // namespace
}  // namespace uwb::bridge
