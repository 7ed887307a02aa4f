#include "uwb/viz/anchor_markers.hpp"

#include <algorithm>

#include "uwb/viz/covariance_ellipsoid.hpp"

namespace uwb::viz {
namespace {

namespace mk = visualization_msgs::msg::Marker_Constants;
using visualization_msgs::msg::Marker;

// A marker of `ns` / `id` with the header every one carries; pose identity, scale 0.
Marker base_marker(const std::string& ns, uint16_t id, int32_t action, const std::string& network,
                   const builtin_interfaces::msg::Time& stamp) {
  Marker m;
  m.header().frame_id(network);
  m.header().stamp(stamp);
  m.ns(ns);
  m.id(id);
  m.action(action);
  m.pose().orientation().w(1.0);
  m.frame_locked(true);
  return m;
}

void set_position(Marker& m, const Eigen::Vector3d& p) {
  m.pose().position().x(p.x());
  m.pose().position().y(p.y());
  m.pose().position().z(p.z());
}

void set_scale(Marker& m, double x, double y, double z) {
  m.scale().x(x);
  m.scale().y(y);
  m.scale().z(z);
}

Marker anchor_sphere(const MapAnchor& a, const std::string& network, const builtin_interfaces::msg::Time& stamp) {
  Marker m = base_marker(kAnchorNamespace, a.id, mk::ADD, network, stamp);
  m.type(mk::SPHERE);
  set_position(m, a.position);
  set_scale(m, kAnchorDiameterM, kAnchorDiameterM, kAnchorDiameterM);
  m.color(to_color(a.fixed ? kFixedColor : kFreeColor));
  return m;
}

Marker anchor_label(const MapAnchor& a, const std::string& network, const builtin_interfaces::msg::Time& stamp) {
  Marker m = base_marker(kLabelNamespace, a.id, mk::ADD, network, stamp);
  m.type(mk::TEXT_VIEW_FACING);
  set_position(m, a.position + Eigen::Vector3d(0.0, 0.0, kLabelLiftM));
  set_scale(m, 0.0, 0.0, kLabelHeightM);  // RViz reads only z for text
  m.color(to_color(kLabelColor));
  m.text(std::to_string(a.id));
  return m;
}

// The 2-sigma ellipsoid, or a DELETE of the previous one when the covariance is not finite.
Marker anchor_ellipsoid(const MapAnchor& a, const std::string& network, const builtin_interfaces::msg::Time& stamp) {
  const std::optional<Ellipsoid> e = covariance_ellipsoid(a.covariance, kEllipsoidSigmas);
  if (!e) return base_marker(kCovarianceNamespace, a.id, mk::DELETE, network, stamp);
  Marker m = base_marker(kCovarianceNamespace, a.id, mk::ADD, network, stamp);
  m.type(mk::SPHERE);
  set_position(m, a.position);
  m.pose().orientation().x(e->orientation.x());
  m.pose().orientation().y(e->orientation.y());
  m.pose().orientation().z(e->orientation.z());
  m.pose().orientation().w(e->orientation.w());
  set_scale(m, e->diameters.x(), e->diameters.y(), e->diameters.z());
  Rgba color = a.fixed ? kFixedColor : kFreeColor;
  color.a = kCovarianceAlpha;
  m.color(to_color(color));
  return m;
}

}  // namespace

std_msgs::msg::ColorRGBA to_color(const Rgba& c) {
  std_msgs::msg::ColorRGBA out;
  out.r(c.r);
  out.g(c.g);
  out.b(c.b);
  out.a(c.a);
  return out;
}

std::vector<uint16_t> shown_ids(const std::vector<MapAnchor>& anchors) {
  std::vector<uint16_t> ids;
  for (const MapAnchor& a : anchors)
    if (a.position.allFinite()) ids.push_back(a.id);
  return ids;
}

visualization_msgs::msg::MarkerArray anchor_markers(const std::vector<MapAnchor>& anchors,
                                                    const std::vector<uint16_t>& previous_ids,
                                                    const std::string& network,
                                                    const builtin_interfaces::msg::Time& stamp) {
  visualization_msgs::msg::MarkerArray out;
  auto& markers = out.markers();
  for (const MapAnchor& a : anchors) {
    if (!a.position.allFinite()) continue;
    markers.push_back(anchor_sphere(a, network, stamp));
    markers.push_back(anchor_label(a, network, stamp));
    markers.push_back(anchor_ellipsoid(a, network, stamp));
  }
  const std::vector<uint16_t> now = shown_ids(anchors);
  for (uint16_t id : previous_ids) {
    if (std::find(now.begin(), now.end(), id) != now.end()) continue;
    for (const char* ns : {kAnchorNamespace, kLabelNamespace, kCovarianceNamespace})
      markers.push_back(base_marker(ns, id, mk::DELETE, network, stamp));
  }
  return out;
}

}  // namespace uwb::viz
