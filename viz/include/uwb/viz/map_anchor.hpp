// What the visualisation needs of one anchor of a map (an AnchorMap entry, a calibrated or a
// propagated map's anchor).
#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace uwb::viz {

struct MapAnchor {
  uint16_t id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();    // metres, map frame
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // m^2, map frame
  bool fixed = false;                                    // anchors[].fixed: its position pins the frame
};

}  // namespace uwb::viz
