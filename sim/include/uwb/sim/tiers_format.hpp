// The TIERS autocalibration firmware's UART output (docs/interfaces.md, Serial protocols; docs/devices.md).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "uwb/sim/world.hpp"

namespace uwb::sim {

inline constexpr std::string_view kTiersBootLine = "Singled Sided Two Way Ranging INIT";
inline constexpr std::string_view kTiersWaitingLine = "Waiting for Start order";
inline constexpr std::string_view kTiersHandoverLine = "responder becomes initiator and viceversa";
inline constexpr std::string_view kTiersLineEnd = "\r\n";
inline constexpr std::string_view kTiersRowEnd = "\r\n ";  // after each matrix row, and once more

// cm = (int)(metres * 100) as the firmware computes it, clamped to 0..65279 so that a value never
// reads as the 255,255 "missing" marker. A value a rounding error below a whole centimetre counts
// as that centimetre (0.29 m is 29 cm, not 28).
int tiers_centimetres(double metres);

// Row i of the matrix: for every j the four bytes mean_msb, mean_lsb, sd_msb, sd_lsb, each
// printed "%d , "; 0 on the diagonal, 255 in all four for a missing pair. No row terminator.
std::vector<std::string> format_tiers_rows(const RangingRound& round);

// The whole matrix as the firmware prints it: every row followed by "\r\n ", then "\r\n ".
std::string format_tiers_matrix(const RangingRound& round);

}  // namespace uwb::sim
