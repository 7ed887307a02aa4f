// An anchor map as the visualization_msgs/msg/MarkerArray RViz shows on /uwb/anchors/markers
// (docs/interfaces.md, TF frames and RViz markers). Per anchor, marker id = anchor id, in three
// namespaces:
//   "anchors"            SPHERE at the anchor, kAnchorDiameterM; fixed anchors kFixedColor, the
//                        others kFreeColor
//   "anchor_ids"         TEXT_VIEW_FACING, the id in decimal, kLabelLiftM above the anchor
//   "anchor_covariance"  SPHERE scaled and turned into the 2-sigma ellipsoid of the anchor's
//                        position covariance (covariance_ellipsoid.hpp), translucent
// and DELETE markers (all three namespaces) for anchors shown before that the map no longer has.
// Every marker: header.frame_id = network, the given stamp, frame_locked, lifetime 0 (forever).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <builtin_interfaces/msg/Time.h>
#include <std_msgs/msg/ColorRGBA.h>
#include <visualization_msgs/msg/MarkerArray.h>

#include "uwb/viz/map_anchor.hpp"

namespace uwb::viz {

inline constexpr const char* kAnchorNamespace = "anchors";
inline constexpr const char* kLabelNamespace = "anchor_ids";
inline constexpr const char* kCovarianceNamespace = "anchor_covariance";
inline constexpr double kAnchorDiameterM = 0.2;
inline constexpr double kLabelHeightM = 0.25;  // TEXT_VIEW_FACING: scale.z is the text's height
inline constexpr double kLabelLiftM = 0.3;
inline constexpr double kEllipsoidSigmas = 2.0;

struct Rgba {
  float r, g, b, a;
};
inline constexpr Rgba kFreeColor{0.12f, 0.47f, 0.71f, 1.0f};   // blue
inline constexpr Rgba kFixedColor{1.0f, 0.50f, 0.05f, 1.0f};   // orange
inline constexpr Rgba kLabelColor{1.0f, 1.0f, 1.0f, 1.0f};     // white
inline constexpr float kCovarianceAlpha = 0.3f;                // the anchor's colour, translucent

std_msgs::msg::ColorRGBA to_color(const Rgba& c);

// The ids a map shows: its anchors with a finite position (pass them as `previous_ids` next time).
std::vector<uint16_t> shown_ids(const std::vector<MapAnchor>& anchors);

// The markers of `anchors` (those with a finite position; an anchor whose covariance is not finite
// gets a DELETE for its ellipsoid), then the DELETEs of `previous_ids` not shown now.
visualization_msgs::msg::MarkerArray anchor_markers(const std::vector<MapAnchor>& anchors,
                                                    const std::vector<uint16_t>& previous_ids,
                                                    const std::string& network,
                                                    const builtin_interfaces::msg::Time& stamp);

}  // namespace uwb::viz
