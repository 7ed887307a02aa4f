#include "diagnostics_message.hpp"

#include "uwb/dds/stamp.hpp"

namespace uwb::bridge_node {

diagnostic_msgs::msg::DiagnosticArray diagnostics_message(const std::vector<bridge::HealthReport>& reports,
                                                          const std::string& frame_id) {
  diagnostic_msgs::msg::DiagnosticArray out;
  out.header(dds::make_header(frame_id));
  out.status().reserve(reports.size());
  for (const bridge::HealthReport& r : reports) {
    diagnostic_msgs::msg::DiagnosticStatus s;
    s.level(static_cast<uint8_t>(r.level));
    s.name(r.name);
    s.message(r.message);
    s.hardware_id(r.hardware_id);
    for (const auto& [key, value] : r.values) {
      diagnostic_msgs::msg::KeyValue kv;
      kv.key(key);
      kv.value(value);
      s.values().push_back(std::move(kv));
    }
    out.status().push_back(std::move(s));
  }
  return out;
}

}  // namespace uwb::bridge_node
