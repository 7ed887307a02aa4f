// A bounded line assembler shared by the text protocols. Bytes go in one at a time (so a parser's
// result never depends on how the stream was chunked); '\n' ends a line, a '\r' before it is
// removed. A line longer than the cap is dropped whole: its bytes are discarded up to the next
// '\n', so memory stays bounded whatever arrives.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace uwb::bridge {

class LineBuffer {
 public:
  enum class Result { Pending, Line, DroppedLine };

  // max_line: the longest line kept (bytes, without the "\r\n"); at least 1.
  explicit LineBuffer(std::size_t max_line);

  // Adds one byte. Returns Line when it completed a line (see line()), DroppedLine when it
  // completed an over-long one (dropped_bytes() tells how many bytes it had), else Pending.
  Result push(char c);

  // The line completed by the last push() that returned Line.
  std::string_view line() const { return line_; }
  // Bytes discarded with the line of the last DroppedLine.
  std::size_t dropped_bytes() const { return dropped_; }

  // The unfinished line so far (empty while discarding an over-long line).
  std::string_view pending() const;
  bool discarding() const { return discarding_; }
  // Removes the last n bytes of the unfinished line (n <= pending().size()).
  void erase_pending_suffix(std::size_t n);
  // Forgets the unfinished line; returns how many bytes it held (discarded ones included).
  std::size_t clear();

  std::size_t max_line() const { return max_; }
  // Bytes held right now (never more than max_line() + 1).
  std::size_t buffered() const { return buf_.size(); }

 private:
  std::size_t max_;
  std::string buf_;
  std::string line_;
  bool discarding_ = false;
  std::size_t discarded_ = 0;  // bytes of the current over-long line
  std::size_t dropped_ = 0;
};

}  // namespace uwb::bridge
