#include "uwb/viz/frames.hpp"

#include <cstdio>

namespace uwb::viz {

std::string anchor_frame(const std::string& network, uint16_t anchor_id) {
  return network + "/anchor_" + std::to_string(anchor_id);
}

std::string tag_frame(const std::string& network, uint16_t tag) {
  char hex[5];
  std::snprintf(hex, sizeof hex, "%04x", static_cast<unsigned>(tag));
  return network + "/tag_" + hex;
}

}  // namespace uwb::viz
