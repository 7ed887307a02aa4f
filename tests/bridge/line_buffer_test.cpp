#include "uwb/bridge/line_buffer.hpp"

#include <gtest/gtest.h>

namespace uwb::bridge {
namespace {

LineBuffer::Result push_all(LineBuffer& b, const std::string& s) {
  LineBuffer::Result r = LineBuffer::Result::Pending;
  for (char c : s) r = b.push(c);
  return r;
}

TEST(LineBuffer, SplitsLinesAndStripsCr) {
  LineBuffer b(16);
  EXPECT_EQ(push_all(b, "abc\r\n"), LineBuffer::Result::Line);
  EXPECT_EQ(b.line(), "abc");
  EXPECT_EQ(push_all(b, "\n"), LineBuffer::Result::Line);
  EXPECT_EQ(b.line(), "");
  EXPECT_EQ(push_all(b, "de"), LineBuffer::Result::Pending);
  EXPECT_EQ(b.pending(), "de");
}

TEST(LineBuffer, ExactlyTheCapFitsOneMoreIsDropped) {
  LineBuffer b(4);
  EXPECT_EQ(push_all(b, "abcd\r\n"), LineBuffer::Result::Line);
  EXPECT_EQ(b.line(), "abcd");
  EXPECT_EQ(push_all(b, "abcde"), LineBuffer::Result::Pending);
  EXPECT_TRUE(b.discarding());
  EXPECT_LE(b.buffered(), 5u);
  EXPECT_EQ(push_all(b, "fgh\r\n"), LineBuffer::Result::DroppedLine);
  EXPECT_EQ(b.dropped_bytes(), 9u);  // "abcdefgh\r"
  EXPECT_EQ(push_all(b, "ok\n"), LineBuffer::Result::Line);
  EXPECT_EQ(b.line(), "ok");
}

TEST(LineBuffer, ClearAndEraseSuffix) {
  LineBuffer b(8);
  push_all(b, "hello");
  b.erase_pending_suffix(2);
  EXPECT_EQ(b.pending(), "hel");
  b.erase_pending_suffix(99);
  EXPECT_EQ(b.pending(), "");
  push_all(b, "abc");
  EXPECT_EQ(b.clear(), 3u);
  EXPECT_THROW(LineBuffer(0), std::invalid_argument);
}

}  // namespace
}  // namespace uwb::bridge
