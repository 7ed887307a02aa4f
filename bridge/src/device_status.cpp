// device_status.hpp: the strings of the device states, and a status in one line.
#include "uwb/bridge/device_status.hpp"

namespace uwb::bridge {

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
