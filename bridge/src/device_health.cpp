#include "uwb/bridge/device_health.hpp"

#include <cstdio>

namespace uwb::bridge {
namespace {

bool connected(DeviceState s) {
  return s != DeviceState::Opening && s != DeviceState::Missing && s != DeviceState::Error;
}

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", s);
  return text;
}

HealthLevel level_of(const DeviceSettings& settings, const DeviceFacts& f, std::string& message) {
  const DeviceState s = f.status.state;
  if (s == DeviceState::Missing || s == DeviceState::Error) return HealthLevel::Error;
  if (s == DeviceState::Opening) return HealthLevel::Warn;
  if (settings.role == DeviceRole::Tag && f.last_range_age_s && *f.last_range_age_s > kTagSilenceWarnS) {
    message += ": no ranges for " + seconds(*f.last_range_age_s) + " s";
    return HealthLevel::Warn;
  }
  return HealthLevel::Ok;
}

}  // namespace

HealthReport device_health(const DeviceSettings& settings, const DeviceFacts& f) {
  HealthReport r;
  const DeviceStatus& st = f.status;
  r.hardware_id = settings.port;
  r.name = std::string("uwb_bridge: ") + to_string(settings.role) + " " + std::to_string(settings.id) + " (" +
           settings.port + ")";
  r.message = st.summary();
  r.level = level_of(settings, f, r.message);
  auto add = [&](const char* key, std::string value) { r.values.emplace_back(key, std::move(value)); };
  add("port", settings.port);
  add("protocol", to_string(settings.protocol));
  add("role", to_string(settings.role));
  add("id", std::to_string(settings.id));
  add("origin", f.origin ? "true" : "false");
  add("connected", connected(st.state) ? "true" : "false");
  add("state", to_string(st.state));
  add("reopens", std::to_string(st.opens > 0 ? st.opens - 1 : 0));
  add("lines_parsed", std::to_string(st.parser.lines));
  add("lines_dropped", std::to_string(st.parser.lines_dropped));
  add("frames_ok", std::to_string(st.parser.frames_ok));
  add("frames_dropped", std::to_string(st.parser.frames_dropped));
  add("bytes_dropped", std::to_string(st.parser.bytes_dropped));
  add("ranges_rejected", std::to_string(st.ranges_rejected));
  add("last_range_age_s", f.last_range_age_s ? seconds(*f.last_range_age_s) : "never");
  if (f.origin) add("last_start", f.last_start.empty() ? "none" : f.last_start);
  return r;
}

}  // namespace uwb::bridge
