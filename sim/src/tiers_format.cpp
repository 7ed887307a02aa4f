#include "uwb/sim/tiers_format.hpp"

#include <algorithm>
#include <cmath>

namespace uwb::sim {

int tiers_centimetres(double metres) {
  if (!(metres > 0.0)) return 0;
  const double cm = std::floor(metres * 100.0 + 1e-6);
  return static_cast<int>(std::min(cm, 65279.0));
}

namespace {
void append_byte(std::string& s, int v) {
  s += std::to_string(v);
  s += " , ";
}
void append_cell(std::string& s, const PairStats& p, bool diagonal) {
  if (diagonal) {
    for (int k = 0; k < 4; ++k) append_byte(s, 0);
    return;
  }
  if (!p.valid) {
    for (int k = 0; k < 4; ++k) append_byte(s, 255);
    return;
  }
  const int mean = tiers_centimetres(p.mean);
  const int sd = tiers_centimetres(p.sd);
  append_byte(s, mean / 256);
  append_byte(s, mean % 256);
  append_byte(s, sd / 256);
  append_byte(s, sd % 256);
}
}  // namespace

std::vector<std::string> format_tiers_rows(const RangingRound& round) {
  std::vector<std::string> rows;
  const std::size_t n = round.size();
  for (std::size_t i = 0; i < n; ++i) {
    std::string row;
    for (std::size_t j = 0; j < n; ++j) append_cell(row, round.at(i, j), i == j);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string format_tiers_matrix(const RangingRound& round) {
  std::string out;
  for (const std::string& row : format_tiers_rows(round)) {
    out += row;
    out += kTiersRowEnd;
  }
  out += kTiersRowEnd;
  return out;
}

}  // namespace uwb::sim
