// The strings of the bridge's enums (device kinds and states).
#include "uwb/bridge/device_kind.hpp"
#include "uwb/bridge/device_status.hpp"

namespace uwb::bridge {

const char* to_string(Protocol p) {
  switch (p) {
    case Protocol::TiersAutocal: return "tiers-autocal";
    case Protocol::PansShell: return "pans-shell";
    case Protocol::PansTlv: return "pans-tlv";
  }
  return "?";
}

const char* to_string(DeviceRole r) { return r == DeviceRole::Anchor ? "anchor" : "tag"; }

const char* to_string(DeviceState s) {
  switch (s) {
    case DeviceState::Opening: return "opening";
    case DeviceState::Missing: return "missing";
    case DeviceState::Error: return "error";
    case DeviceState::Idle: return "idle";
    case DeviceState::WaitingForRound: return "waiting for round";
    case DeviceState::EnteringShell: return "entering shell";
    case DeviceState::StartingStream: return "starting stream";
    case DeviceState::Streaming: return "streaming";
    case DeviceState::TlvMode: return "tlv mode";
    case DeviceState::Polling: return "polling";
  }
  return "?";
}

std::string DeviceStatus::summary() const {
  std::string s = to_string(state);
  if (!detail.empty()) s += ": " + detail;
  return s;
}

}  // namespace uwb::bridge
