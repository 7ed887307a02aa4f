// Parser for the tiers-autocal firmware's output (docs/interfaces.md, Serial protocols): the N×N
// measurement matrix printed after a calibration round. N lines, line i holding N groups of four
// decimal bytes `mean_msb , mean_lsb , sd_msb , sd_lsb` for the pair (anchor i → anchor j), every
// value followed by " , ", every line ending "\r\n ", then one more "\r\n ". Centimetres = msb*256 + lsb;
// `255 , 255` = no measurement. The firmware's other lines are ignored.
//
// Incremental and pure: feed() any chunking of the bytes and get the same rounds. A matrix with
// the wrong number of rows or values, a value above 255, junk inside it or an over-long line is
// dropped whole and counted; nothing is ever guessed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "uwb/bridge/line_buffer.hpp"
#include "uwb/bridge/parser_stats.hpp"

namespace uwb::bridge {

struct TiersCell {
  uint16_t distance_cm = 0;
  std::optional<uint16_t> sd_cm;  // nullopt: the SD bytes were 255 , 255
};

struct TiersRound {
  std::size_t n = 0;
  std::vector<std::optional<TiersCell>> cells;  // row-major n×n; nullopt = no measurement (and
                                                // always on the diagonal)

  // Pair (anchor i → anchor j); i, j < n.
  const std::optional<TiersCell>& at(std::size_t i, std::size_t j) const { return cells[i * n + j]; }
};

class TiersParser {
 public:
  static constexpr std::size_t kMaxAnchors = 256;

  // n: the deployment's anchor count, 1..kMaxAnchors (std::invalid_argument otherwise).
  explicit TiersParser(std::size_t n);

  // Consumes bytes; returns the rounds they completed (usually none or one).
  std::vector<TiersRound> feed(const uint8_t* data, std::size_t size);
  // Forgets any half-received matrix (counted as dropped); e.g. when the port was reopened.
  void reset();

  std::size_t n() const { return n_; }
  const ParserStats& stats() const { return stats_; }
  // Bytes held right now (bounded by the line cap plus one matrix).
  std::size_t buffered_bytes() const { return lines_.buffered(); }

 private:
  void on_line(std::string_view line, std::vector<TiersRound>& out);
  bool parse_row(std::string_view line, std::size_t row);
  void drop_matrix();

  std::size_t n_;
  LineBuffer lines_;
  ParserStats stats_;
  TiersRound cur_;
  std::size_t rows_ = 0;   // rows collected into cur_
  bool broken_ = false;    // the matrix being collected has a bad line: drop it at its end
};

}  // namespace uwb::bridge
