// What the origin anchor's bridge last said about its device on /diagnostics, so that a round that
// never came fails with the cause an operator can act on: "no ranges within 10 s: the origin
// anchor's bridge reports its device /dev/ttyACM0 not connected (missing: ...)". Only the calibrator
// knows that the round is late, only the bridge knows why. Free of DDS: the node feeds it the
// statuses of each DiagnosticArray as plain data (dds::from_diagnostic_array).
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "uwb/dds/diagnostic.hpp"

namespace uwb::calibrator_node {

class OriginDeviceWatch {
 public:
  using Clock = std::chrono::steady_clock;
  // A report older than this is not quoted as the device's state (its bridge may be gone).
  static constexpr std::chrono::seconds kStale{3};

  // One DiagnosticStatus; only the one with origin=true (the bridge that writes START) is kept.
  void on_status(const dds::Diagnostic& status, Clock::time_point now);

  // Why START got no round, as far as the bridge knows: text to append after "no ranges within N s: ".
  std::string cause(Clock::time_point now) const;

 private:
  struct Report {
    dds::Diagnostic status;
    Clock::time_point at;
  };
  std::optional<Report> last_;
};

}  // namespace uwb::calibrator_node
