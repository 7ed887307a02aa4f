// Everything the bridge needs to run one device, independent of the deployment file loader
// (from_deployment.hpp fills it from a uwb::config::Deployment), and the factories that turn it
// into a session and a runner.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "uwb/bridge/clock.hpp"
#include "uwb/bridge/device_kind.hpp"
#include "uwb/bridge/device_runner.hpp"
#include "uwb/bridge/range.hpp"
#include "uwb/bridge/session.hpp"

namespace uwb::bridge {

struct DeviceSettings {
  std::string port;
  int baud = 115200;
  Protocol protocol = Protocol::TiersAutocal;
  DeviceRole role = DeviceRole::Anchor;
  uint16_t id = 0;                  // anchor id, or the tag's 16-bit short address
  RangeCorrection correction;       // range_scale, range_offset
  std::vector<uint16_t> anchor_ids; // tiers-autocal: the deployment's `anchors`, in order
  uint16_t samples_per_pair = 5;    // tiers-autocal: Range.samples (the firmware's MAX_ITER)
  Duration round_timeout = std::chrono::seconds(10);  // tiers-autocal
};

// True for the tiers-autocal device of the first anchor in `anchors`: the initiator, the one
// device that start_round() should go to (the others only print their banner).
bool is_round_initiator(const DeviceSettings& settings);

// The session for the device's protocol, with default timings. std::invalid_argument with a
// one-line reason when the settings cannot work (no anchors for tiers-autocal, duplicate ids, ...).
std::unique_ptr<Session> make_session(const DeviceSettings& settings);

// A runner on settings.port / settings.baud with make_session(settings).
std::unique_ptr<DeviceRunner> make_runner(const DeviceSettings& settings, ReopenBackoff backoff = {});

}  // namespace uwb::bridge
