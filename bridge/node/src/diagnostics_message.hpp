// The bridge's device health reports as one diagnostic_msgs/msg/DiagnosticArray for /diagnostics.
#pragma once

#include <string>
#include <vector>

#include <diagnostic_msgs/msg/DiagnosticArray.h>

#include "uwb/bridge/device_health.hpp"

namespace uwb::bridge_node {

diagnostic_msgs::msg::DiagnosticArray diagnostics_message(const std::vector<bridge::HealthReport>& reports,
                                                          const std::string& frame_id);

}  // namespace uwb::bridge_node
