#include "uwb/viz/transforms.hpp"

#include "uwb/viz/frames.hpp"

namespace uwb::viz {

geometry_msgs::msg::TransformStamped translation(const std::string& parent, const std::string& child,
                                                 const builtin_interfaces::msg::Time& stamp,
                                                 const Eigen::Vector3d& t) {
  geometry_msgs::msg::TransformStamped out;
  out.header().stamp(stamp);
  out.header().frame_id(parent);
  out.child_frame_id(child);
  out.transform().translation().x(t.x());
  out.transform().translation().y(t.y());
  out.transform().translation().z(t.z());
  out.transform().rotation().x(0.0);
  out.transform().rotation().y(0.0);
  out.transform().rotation().z(0.0);
  out.transform().rotation().w(1.0);
  return out;
}

tf2_msgs::msg::TFMessage anchor_transforms(const std::vector<MapAnchor>& anchors, const std::string& network,
                                           const builtin_interfaces::msg::Time& stamp) {
  tf2_msgs::msg::TFMessage out;
  for (const MapAnchor& a : anchors)
    if (a.position.allFinite())
      out.transforms().push_back(translation(network, anchor_frame(network, a.id), stamp, a.position));
  return out;
}

tf2_msgs::msg::TFMessage tag_transform(uint16_t tag, const Eigen::Vector3d& position, const std::string& network,
                                       const builtin_interfaces::msg::Time& stamp) {
  tf2_msgs::msg::TFMessage out;
  if (position.allFinite()) out.transforms().push_back(translation(network, tag_frame(network, tag), stamp, position));
  return out;
}

}  // namespace uwb::viz
