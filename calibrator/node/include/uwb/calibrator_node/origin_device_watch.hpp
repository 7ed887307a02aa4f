// What the origin anchor's bridge last said about its device on /diagnostics, so that a round that
// never came fails with the cause an operator can act on: "no ranges within 10 s: the origin
// anchor's bridge reports its device /dev/ttyACM0 not connected (missing: ...)". Only the calibrator
// knows that the round is late, only the bridge knows why. Free of DDS: the node feeds it the
// statuses of each DiagnosticArray.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace uwb::calibrator_node {

class OriginDeviceWatch {
 public:
  using Clock = std::chrono::steady_clock;
  using Values = std::map<std::string, std::string>;
  // A report older than this is not quoted as the device's state (its bridge may be gone).
  static constexpr std::chrono::seconds kStale{3};

  // One DiagnosticStatus; only the one with origin=true (the bridge that writes START) is kept.
  void on_status(uint8_t level, const std::string& message, const std::string& hardware_id, const Values& values,
                 Clock::time_point now);

  // Why START got no round, as far as the bridge knows: text to append after "no ranges within N s: ".
  std::string cause(Clock::time_point now) const;

 private:
  struct Report {
    uint8_t level = 0;
    std::string message, hardware_id;
    Values values;
    Clock::time_point at;
  };
  std::optional<Report> last_;
};

}  // namespace uwb::calibrator_node
