// Parser for the Decawave PANS UART shell (docs/interfaces.md, Serial protocols; docs/devices.md):
// the prompt `dwm> `, the TLV-mode reply `@\x01\x01` (40 01 01), info lines `[000044.950 INF] ...`,
// echoed commands, and the `lec` CSV stream
//   DIST,<n>,AN0,<id4hex>,<x>,<y>,<z>,<dist>,...,AN<n-1>,...[,POS,<x>,<y>,<z>,<qf>]
// in metres. A DIST line is accepted only when it holds exactly n anchors, each tagged AN0..AN<n-1>
// in order, and nothing but an optional POS group after them: interleaved lines (docs/devices.md) and
// truncated ones are dropped and counted, never split by position.
//
// Incremental and pure: bytes are processed one at a time, so any chunking gives the same events.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "uwb/bridge/line_buffer.hpp"
#include "uwb/bridge/parser_stats.hpp"
#include "uwb/bridge/range.hpp"

namespace uwb::bridge {

struct ShellAnchorRange {
  uint16_t anchor_id = 0;          // the 16-bit address, from 4 hex digits
  double x = 0.0, y = 0.0, z = 0.0;  // the anchor's position as the tag's PANS knows it, metres
  double distance_m = 0.0;         // raw, uncorrected
};

struct ShellTagUpdate {
  std::vector<ShellAnchorRange> anchors;
  std::optional<ReportedPosition> position;  // the POS group, when present
};

struct ShellEvent {
  enum class Kind {
    Prompt,        // "dwm> " at the start of a line
    TlvModeReply,  // 40 01 01: the device is in TLV mode
    InfoLine,      // "[000044.950 INF] ..." (text = the whole line)
    EchoLine,      // text typed after a prompt on the same line, e.g. "lec" (text = it)
    TextLine,      // any other printable line: banners, help, ... (text = it)
    TagUpdate,     // a valid DIST line (update)
  };
  Kind kind = Kind::TextLine;
  std::string text;
  ShellTagUpdate update;
};

class PansShellParser {
 public:
  static constexpr std::size_t kMaxLine = 1024;

  PansShellParser();

  // Consumes bytes; returns the events they completed, in order.
  std::vector<ShellEvent> feed(const uint8_t* data, std::size_t size);
  // Forgets an unfinished line (its bytes are counted as dropped).
  void reset();

  const ParserStats& stats() const { return stats_; }
  std::size_t buffered_bytes() const { return lines_.buffered(); }

  // Parses one DIST line (without "\r\n"); nullopt when it is not exactly valid.
  static std::optional<ShellTagUpdate> parse_dist(std::string_view line);

 private:
  void on_byte(char c, std::vector<ShellEvent>& out);
  void on_line(std::string_view line, std::vector<ShellEvent>& out);

  LineBuffer lines_;
  ParserStats stats_;
  bool after_prompt_ = false;  // the current line started with a prompt
};

}  // namespace uwb::bridge
