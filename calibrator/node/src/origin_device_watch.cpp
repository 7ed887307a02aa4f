#include "uwb/calibrator_node/origin_device_watch.hpp"

#include <fmt/format.h>

namespace uwb::calibrator_node {

void OriginDeviceWatch::on_status(const dds::Diagnostic& status, Clock::time_point now) {
  if (status.value("origin", "false") != "true") return;
  last_ = Report{status, now};
}

std::string OriginDeviceWatch::cause(Clock::time_point now) const {
  if (!last_) return "no bridge has reported the origin anchor's device on /diagnostics (is its uwb_bridge running?)";
  const dds::Diagnostic& r = last_->status;
  const double age = std::chrono::duration<double>(now - last_->at).count();
  if (now - last_->at > kStale)
    return fmt::format("the origin anchor's bridge has not reported for {:.0f} s (is its uwb_bridge running?); "
                       "it last said its device {} was {}", age, r.hardware_id, r.message);
  const std::string start = r.value("last_start");
  const std::string start_note = start.empty() || start == "none" ? "" : "; last START: " + start;
  if (r.value("connected", "true") == "false")
    return fmt::format("the origin anchor's bridge reports its device {} not connected ({}){}", r.hardware_id,
                       r.message, start_note);
  return fmt::format("the origin anchor's bridge reports its device {} {}{}", r.hardware_id, r.message, start_note);
}

}  // namespace uwb::calibrator_node
