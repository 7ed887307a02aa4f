// Text for operators: the name of a CalibrationStatus state and a terminal progress bar.
#pragma once

#include <cstdint>
#include <string>

namespace uwb::dds {

// "IDLE", "MEASURING", "SOLVING", "DONE", "FAILED", or "UNKNOWN".
const char* calibration_state_name(uint8_t state);
// "[###-------]" for fraction 0.3 and width 10 (NaN and out-of-range fractions are clamped).
std::string progress_bar(double fraction, int width);
// The bar followed by the percentage: "[###-------]  30%".
std::string progress_bar_percent(double fraction, int width);

}  // namespace uwb::dds
