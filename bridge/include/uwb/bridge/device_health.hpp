// One device's health, as the bridge reports it on /diagnostics (one diagnostic_msgs/DiagnosticStatus
// per device, built by the node from this): a level an operator can act on, one line saying why,
// and the counters behind it as key/value pairs.
//
// Level: ERROR while the port is missing or unusable (unplugged, busy, no permission), WARN while it
// is being opened or a tag device has stopped delivering, OK otherwise. The origin anchor's device
// also says what became of the last START (written, held while reconnecting, failed and why).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "uwb/bridge/device_settings.hpp"
#include "uwb/bridge/device_status.hpp"

namespace uwb::bridge {

enum class HealthLevel : uint8_t { Ok = 0, Warn = 1, Error = 2, Stale = 3 };  // DiagnosticStatus's values

struct HealthReport {
  HealthLevel level = HealthLevel::Ok;
  std::string name;         // "uwb_bridge: anchor 1 (/dev/ttyACM0)"
  std::string message;      // "streaming", "missing: /dev/ttyACM0: No such file or directory"
  std::string hardware_id;  // the port path
  std::vector<std::pair<std::string, std::string>> values;
};

struct DeviceFacts {
  DeviceStatus status;
  bool origin = false;                     // START goes to this device
  std::optional<double> last_range_age_s;  // since the last range it delivered; nullopt = none yet
  std::string last_start;                  // "request 7: written" ...; empty = no START yet
};

// A tag device that delivered ranges and then none for this long is WARN ("no ranges for 2.0 s").
inline constexpr double kTagSilenceWarnS = 2.0;

HealthReport device_health(const DeviceSettings& settings, const DeviceFacts& facts);

}  // namespace uwb::bridge
