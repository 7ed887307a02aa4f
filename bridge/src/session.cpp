#include "uwb/bridge/session.hpp"

#include <cmath>

#include "uwb/bridge/device_kind.hpp"

namespace uwb::bridge {

const char* to_string(StartResult r) {
  switch (r) {
    case StartResult::Started: return "started";
    case StartResult::Held: return "held: the device is not connected; START goes out when it is back";
    case StartResult::Busy: return "busy: a round is already running";
    case StartResult::NotSupported: return "this protocol has no calibration rounds";
  }
  return "?";
}

StartResult Session::start_round(TimePoint) { return StartResult::NotSupported; }
bool Session::abort_round(TimePoint) { return false; }

std::string Session::take_output() {
  std::string out;
  out.swap(output_);
  return out;
}

std::vector<DeviceEvent> Session::take_events() {
  std::vector<DeviceEvent> out(std::make_move_iterator(events_.begin()),
                               std::make_move_iterator(events_.end()));
  events_.clear();
  return out;
}

void Session::write(std::string_view bytes) {
  if (!connected_ || output_.size() + bytes.size() > kMaxQueuedOutput) return;
  output_.append(bytes);
}

void Session::emit(DeviceEvent e) {
  if (events_.size() >= kMaxQueuedEvents) {
    events_.pop_front();
    ++events_dropped_;
  }
  events_.push_back(std::move(e));
}

void Session::set_connected(bool c) {
  connected_ = c;
  if (!c) output_.clear();
}

std::optional<Range> Session::make_range(const RangeCorrection& c, uint16_t initiator,
                                         uint16_t responder, RangeKind kind, double raw_m,
                                         double raw_sd_m, uint16_t samples, uint8_t quality) {
  const auto d = c.distance(raw_m);
  if (!d) {
    ++ranges_rejected_;
    return std::nullopt;
  }
  Range r;
  r.initiator = initiator;
  r.responder = responder;
  r.kind = kind;
  r.distance = static_cast<float>(*d);
  r.stddev = static_cast<float>(c.stddev(raw_sd_m));
  r.samples = samples;
  r.quality = quality > 100 ? 100 : quality;
  return r;
}

}  // namespace uwb::bridge
