#include "uwb/calibrator_node/origin_device_watch.hpp"

#include <fmt/format.h>

namespace uwb::calibrator_node {
namespace {

std::string value_or(const OriginDeviceWatch::Values& v, const std::string& key, const std::string& fallback) {
  const auto it = v.find(key);
  return it == v.end() ? fallback : it->second;
}

}  // namespace

void OriginDeviceWatch::on_status(uint8_t level, const std::string& message, const std::string& hardware_id,
                                  const Values& values, Clock::time_point now) {
  if (value_or(values, "origin", "false") != "true") return;
  last_ = Report{level, message, hardware_id, values, now};
}

std::string OriginDeviceWatch::cause(Clock::time_point now) const {
  if (!last_) return "no bridge has reported the origin anchor's device on /diagnostics (is its uwb_bridge running?)";
  const Report& r = *last_;
  const double age = std::chrono::duration<double>(now - r.at).count();
  if (now - r.at > kStale)
    return fmt::format("the origin anchor's bridge has not reported for {:.0f} s (is its uwb_bridge running?); "
                       "it last said its device {} was {}", age, r.hardware_id, r.message);
  const std::string start = value_or(r.values, "last_start", "");
  const std::string start_note = start.empty() || start == "none" ? "" : "; last START: " + start;
  if (value_or(r.values, "connected", "true") == "false")
    return fmt::format("the origin anchor's bridge reports its device {} not connected ({}){}", r.hardware_id,
                       r.message, start_note);
  return fmt::format("the origin anchor's bridge reports its device {} {}{}", r.hardware_id, r.message, start_note);
}

}  // namespace uwb::calibrator_node
