// One DiagnosticStatus (diagnostic_msgs/msg/DiagnosticStatus) as plain data, free of DDS: what a
// node reports is computed and tested without a participant, and what it reads from another
// node's /diagnostics is looked at the same way (dds/diagnostics.hpp converts both ways).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace uwb::dds {

struct Diagnostic {
  enum Level : uint8_t { Ok = 0, Warn = 1, Error = 2, Stale = 3 };  // DiagnosticStatus's constants
  uint8_t level = Ok;
  std::string name;         // "uwb_calibrator: demo"
  std::string message;      // one line: why this level
  std::string hardware_id;  // a device path, or the network
  std::vector<std::pair<std::string, std::string>> values;

  void add(const char* key, std::string value) { values.emplace_back(key, std::move(value)); }
  // The first value under `key`, or `fallback` when there is none.
  std::string value(std::string_view key, std::string fallback = {}) const {
    for (const auto& [k, v] : values)
      if (k == key) return v;
    return fallback;
  }
};

}  // namespace uwb::dds
