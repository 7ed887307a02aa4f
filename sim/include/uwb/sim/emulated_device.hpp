// One emulated DWM1001 behind a serial port: fed with the host's bytes and with time.
#pragma once

#include <optional>
#include <string_view>

#include "uwb/sim/byte_sink.hpp"
#include "uwb/sim/clock.hpp"

namespace uwb::sim {

class EmulatedDevice {
 public:
  explicit EmulatedDevice(ByteSink& out) : out_(out) {}
  virtual ~EmulatedDevice() = default;
  EmulatedDevice(const EmulatedDevice&) = delete;
  EmulatedDevice& operator=(const EmulatedDevice&) = delete;

  // Power-on or reset: back to the initial state, printing what the firmware prints at boot.
  virtual void boot(TimePoint now) = 0;
  // Bytes the host wrote.
  virtual void receive(std::string_view bytes, TimePoint now) = 0;
  // Called at (or after) next_deadline().
  virtual void tick(TimePoint now) = 0;
  virtual std::optional<TimePoint> next_deadline() const = 0;
  // Fault: the device ignores shell entry and stays in TLV mode (PANS only; others ignore it).
  virtual void set_stuck_in_tlv(bool stuck) { (void)stuck; }

 protected:
  ByteSink& out_;
};

}  // namespace uwb::sim
