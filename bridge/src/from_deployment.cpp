#include "uwb/bridge/from_deployment.hpp"

#include <chrono>

namespace uwb::bridge {

DeviceSettings device_settings(const config::Deployment& d, const config::DeviceConfig& dev) {
  DeviceSettings s;
  s.port = dev.port;
  s.baud = dev.baud;
  s.protocol = dev.protocol;
  s.role = dev.role;
  s.id = dev.id;
  s.correction = RangeCorrection{dev.range_scale, dev.range_offset};
  s.anchor_ids.reserve(d.anchors.size());
  for (const auto& a : d.anchors) s.anchor_ids.push_back(a.id);
  if (d.calibrator.round_timeout_s > 0.0) {
    s.round_timeout = std::chrono::duration_cast<Duration>(std::chrono::duration<double>(d.calibrator.round_timeout_s));
  }
  return s;
}

std::vector<DeviceSettings> device_settings(const config::Deployment& d) {
  std::vector<DeviceSettings> out;
  out.reserve(d.devices.size());
  for (const auto& dev : d.devices) out.push_back(device_settings(d, dev));
  return out;
}

}  // namespace uwb::bridge
