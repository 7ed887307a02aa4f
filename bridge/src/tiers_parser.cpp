#include "uwb/bridge/tiers_parser.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <string_view>

#include "text_fields.hpp"

namespace uwb::bridge {

namespace {

// The firmware prints 255 in both bytes of a mean or SD it has no measurement for.
constexpr uint32_t kMissing = 255;

// A row for n anchors is at most 4n values of "255 , " (6 bytes) plus the leading blank.
std::size_t line_cap(std::size_t n) { return std::max<std::size_t>(1024, 6 * 4 * n + 64); }

bool known_text(std::string_view line) {
  return line == "Singled Sided Two Way Ranging INIT" ||
         line == "responder becomes initiator and viceversa" || line == "Waiting for Start order";
}

}  // namespace

TiersParser::TiersParser(std::size_t n) : n_(n), lines_(line_cap(n <= kMaxAnchors ? n : 1)) {
  if (n == 0 || n > kMaxAnchors) {
    throw std::invalid_argument("tiers-autocal parser: anchor count " + std::to_string(n) +
                                " is outside 1.." + std::to_string(kMaxAnchors));
  }
  cur_.n = n_;
  cur_.cells.assign(n_ * n_, std::nullopt);
}

std::vector<TiersRound> TiersParser::feed(const uint8_t* data, std::size_t size) {
  std::vector<TiersRound> out;
  stats_.bytes += size;
  for (std::size_t k = 0; k < size; ++k) {
    switch (lines_.push(static_cast<char>(data[k]))) {
      case LineBuffer::Result::Pending:
        break;
      case LineBuffer::Result::Line:
        ++stats_.lines;
        on_line(lines_.line(), out);
        break;
      case LineBuffer::Result::DroppedLine:
        ++stats_.lines;
        ++stats_.lines_dropped;
        stats_.bytes_dropped += lines_.dropped_bytes();
        if (rows_ > 0) broken_ = true;
        break;
    }
  }
  return out;
}

void TiersParser::reset() {
  stats_.bytes_dropped += lines_.clear();
  if (rows_ > 0 || broken_) drop_matrix();
}

void TiersParser::drop_matrix() {
  ++stats_.frames_dropped;
  rows_ = 0;
  broken_ = false;
  std::fill(cur_.cells.begin(), cur_.cells.end(), std::nullopt);
}

void TiersParser::on_line(std::string_view raw, std::vector<TiersRound>& out) {
  const std::string_view line = text::trim(raw);
  if (line.empty()) {  // the extra "\r\n " that ends a matrix
    if (rows_ == 0 && !broken_) return;  // a blank line outside a matrix
    if (rows_ == n_ && !broken_) {
      ++stats_.frames_ok;
      out.push_back(cur_);
      rows_ = 0;
      std::fill(cur_.cells.begin(), cur_.cells.end(), std::nullopt);
    } else {
      drop_matrix();
    }
    return;
  }
  if (line.front() >= '0' && line.front() <= '9') {  // a matrix row
    if (broken_ || rows_ >= n_ || !parse_row(line, rows_)) {
      ++stats_.lines_dropped;
      stats_.bytes_dropped += raw.size();
      broken_ = true;
      return;
    }
    ++rows_;
    return;
  }
  if (known_text(line)) {
    ++stats_.lines_ignored;
  } else {
    ++stats_.lines_dropped;
    stats_.bytes_dropped += raw.size();
  }
  // Text inside a matrix means the matrix lost its terminator or was cut: drop it.
  if (rows_ > 0 || broken_) drop_matrix();
}

bool TiersParser::parse_row(std::string_view line, std::size_t row) {
  const std::size_t values = 4 * n_;
  const auto fields = text::split_commas(line, values + 1);
  // Every value is followed by " , ", so the text after the last comma is empty.
  if (!fields || fields->size() != values + 1 || !text::trim(fields->back()).empty()) return false;
  uint32_t v[4];
  for (std::size_t j = 0; j < n_; ++j) {
    for (std::size_t b = 0; b < 4; ++b) {
      const auto parsed = text::parse_unsigned(text::trim((*fields)[4 * j + b]), 255, 3);
      if (!parsed) return false;
      v[b] = *parsed;
    }
    const bool mean_missing = v[0] == kMissing && v[1] == kMissing;
    const bool sd_missing = v[2] == kMissing && v[3] == kMissing;
    if (j == row) {  // the diagonal: all zero, or all "no measurement"
      const bool zero = v[0] == 0 && v[1] == 0 && v[2] == 0 && v[3] == 0;
      if (!zero && !(mean_missing && sd_missing)) return false;
      continue;
    }
    if (mean_missing) continue;
    TiersCell cell;
    cell.distance_cm = static_cast<uint16_t>(v[0] * 256 + v[1]);
    if (!sd_missing) cell.sd_cm = static_cast<uint16_t>(v[2] * 256 + v[3]);
    cur_.cells[row * n_ + j] = cell;
  }
  return true;
}

}  // namespace uwb::bridge
