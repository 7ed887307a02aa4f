#include "uwb/dds/status_text.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <uwb_msgs/msg/CalibrationStatus.h>

namespace uwb::dds {

const char* calibration_state_name(uint8_t state) {
  namespace st = uwb_msgs::msg::CalibrationStatus_Constants;
  switch (state) {
    case st::IDLE: return "IDLE";
    case st::MEASURING: return "MEASURING";
    case st::SOLVING: return "SOLVING";
    case st::DONE: return "DONE";
    case st::FAILED: return "FAILED";
    default: return "UNKNOWN";
  }
}

std::string progress_bar(double fraction, int width) {
  const double p = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 0.0;
  const int full = static_cast<int>(std::lround(p * width));
  return "[" + std::string(static_cast<size_t>(full), '#') + std::string(static_cast<size_t>(width - full), '-') + "]";
}

std::string progress_bar_percent(double fraction, int width) {
  const double p = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 0.0;
  return fmt::format("{} {:3.0f}%", progress_bar(p, width), 100.0 * p);
}

}  // namespace uwb::dds
