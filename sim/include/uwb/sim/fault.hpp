// Faults the emulator can inject into a device, from the schedule in the config (sim.faults) or at
// run time (the control FIFO, see emulator.hpp).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace uwb::sim {

enum class FaultKind {
  Garbage,   // `count` random bytes on the device's output now
  Truncate,  // the next `count` lines (or TLV frames) lose at least their last quarter
  Vanish,    // the device is unplugged: pty closed, link removed; back after duration_s (0 = never)
  StuckTlv,  // a PANS device ignores shell entry (answers 40 01 01) for duration_s
  Hang,      // the device neither reads nor writes for duration_s, then reboots (watchdog)
};

const char* to_string(FaultKind kind);  // garbage | truncate | vanish | stuck_tlv | hang
std::optional<FaultKind> fault_kind_from_string(std::string_view name);

struct Fault {
  FaultKind kind = FaultKind::Garbage;
  std::string port;         // the device: its port path as in the deployment, or that path's file name
  double at_s = 0.0;        // schedule: seconds after the start
  double duration_s = 0.0;  // vanish, stuck_tlv, hang
  int count = 0;            // garbage: bytes; truncate: records
};

// Default amount for a kind: garbage 32 bytes, truncate 1 record, timed faults 2 s.
Fault make_fault(FaultKind kind, std::string port, std::optional<double> amount = std::nullopt);

// A control command: "<kind> <port> [amount]", amount as in make_fault (bytes, records, or
// seconds). Throws std::invalid_argument with the reason.
Fault parse_fault_command(std::string_view line);

}  // namespace uwb::sim
