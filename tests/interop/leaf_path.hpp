// Paths of leaves: "header" + "stamp" -> "header.stamp", "anchors" + 2 -> "anchors[2]".
#pragma once

#include <cstddef>
#include <string>

namespace uwb::interop {

inline std::string field(const std::string& at, const char* name) {
  return at.empty() ? std::string(name) : at + "." + name;
}
inline std::string element(const std::string& at, std::size_t i) {
  return at + "[" + std::to_string(i) + "]";
}

}  // namespace uwb::interop
