#include "uwb/calibrator_node/map_message.hpp"

#include "uwb/dds/convert.hpp"
#include "uwb/dds/stamp.hpp"

namespace uwb::calibrator_node {

uwb_msgs::msg::Anchor to_message(const calibration::AnchorEstimate& a) {
  uwb_msgs::msg::Anchor out;
  out.id(a.id);
  out.position(dds::to_point(a.position));
  out.covariance(dds::to_row_major(a.covariance));
  out.is_fixed(a.is_fixed);
  out.range_offset(a.range_offset);
  out.range_offset_variance(a.range_offset_variance);
  return out;
}

uwb_msgs::msg::AnchorMap to_message(const StoredMap& map, const std::string& network) {
  uwb_msgs::msg::AnchorMap m;
  m.header(dds::make_header(network));
  m.calibration_id(map.calibration_id);
  m.request_id(map.request_id);
  m.residual_rms(static_cast<float>(map.residual_rms));
  for (const auto& a : map.anchors) m.anchors().push_back(to_message(a));
  return m;
}

}  // namespace uwb::calibrator_node
