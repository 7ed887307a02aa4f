// What a device is doing, for the bridge to log and publish.
#pragma once

#include <cstdint>
#include <string>

#include "uwb/bridge/parser_stats.hpp"

namespace uwb::bridge {

enum class DeviceState {
  Opening,          // "opening": not tried yet
  Missing,          // "missing": the port path does not exist (retrying with backoff)
  Error,            // "error": the port exists but cannot be used (busy, permissions, termios)
  Idle,             // "idle": tiers-autocal, connected, no round requested
  WaitingForRound,  // "waiting for round": tiers-autocal, `S` written, matrix not yet in
  EnteringShell,    // "entering shell": pans-shell, sending `\r\r` until the prompt comes
  StartingStream,   // "starting stream": pans-shell, `lec` sent, no DIST line yet
  Streaming,        // "streaming": pans-shell, DIST lines arriving
  TlvMode,          // "tlv mode": pans-shell, the device answers `@\x01\x01` and no prompt
  Polling,          // "polling": pans-tlv, dwm_loc_get at 10 Hz
};

// The exact strings above.
const char* to_string(DeviceState s);

struct DeviceStatus {
  std::string port;
  DeviceState state = DeviceState::Opening;
  std::string detail;            // the reason or extra information; may be empty
  ParserStats parser;
  uint64_t ranges_rejected = 0;  // corrected distance negative or not finite
  uint64_t opens = 0;            // successful opens of the port
  uint64_t bytes_read = 0;
  uint64_t bytes_written = 0;

  // "streaming" or "missing: /dev/ttyACM0: No such file or directory".
  std::string summary() const;
};

}  // namespace uwb::bridge
