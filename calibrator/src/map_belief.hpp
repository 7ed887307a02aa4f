// The map refiner's state: a Gaussian belief over the anchors' free coordinates and the devices'
// range offsets, with its full covariance.
//
// State vector theta = [free position coordinates, anchor by anchor, axis by axis; then one range
// offset per anchor]. A coordinate is free when the dimensions allow it (2-D: x and y), the anchor
// is neither fixed nor moving, and the map gave it a variance (the gauge's held coordinates have
// none). Held coordinates stay at their value and are not in theta.
#pragma once

#include "uwb/calibration/map_refiner.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace uwb::calibration::detail {

struct MapBelief {
  std::vector<AnchorEstimate> anchors;           // positions (held and free), ids, is_fixed
  std::vector<std::array<int, 3>> index;         // per anchor and axis: index into theta, or -1
  int npos = 0;                                  // free position coordinates
  Eigen::VectorXd offset;                        // per anchor
  Eigen::MatrixXd cov;                           // over theta (npos + anchors)
  std::vector<bool> offset_known;                // the map estimated it (else the refiner's prior)
  double stamp_s = 0.0;

  int size() const { return npos + static_cast<int>(anchors.size()); }
  int offset_index(std::size_t i) const { return npos + static_cast<int>(i); }
  bool any_free(std::size_t i) const { return index[i][0] >= 0 || index[i][1] >= 0 || index[i][2] >= 0; }
  int anchor_of(std::uint16_t id) const;  // index into anchors, or -1
  Eigen::VectorXd mean() const;          // theta
  void set_mean(const Eigen::VectorXd& theta);
};

// `joint`: covariance over [3 position coordinates per anchor, then one offset per anchor]
// (Result::joint_covariance), or null: each anchor's own covariance and offset variance.
MapBelief make_belief(const std::vector<AnchorEstimate>& map, double stamp_s, const Eigen::MatrixXd* joint,
                      const std::vector<std::uint16_t>& moving, const RefinerOptions& options);

// The random walk from belief.stamp_s to stamp_s (never backwards).
void diffuse(MapBelief& belief, double stamp_s, const RefinerOptions& options);

// The belief as a map: positions, each anchor's marginal covariance, the offsets, and each
// offset's variance about the offsets' mean (their common value trades with the tags' own offsets,
// so the localizer needs only the deviations; offsets_of() keeps the whole variance).
std::vector<AnchorEstimate> to_map(const MapBelief& belief);
// Each device's offset with its whole marginal variance (the common value's included).
std::vector<CarriedOffset> offsets_of(const MapBelief& belief);

}  // namespace uwb::calibration::detail
