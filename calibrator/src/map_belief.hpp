// The map refiner's state: a Gaussian belief over the anchors' free coordinates and the devices'
// range offsets, with its full covariance.
//
// State vector theta = [free position coordinates, anchor by anchor, axis by axis; then one range
// offset per anchor] (ThetaLayout). A coordinate is free when the dimensions allow it (2-D: x and
// y), the anchor is neither fixed nor moving, and the map gave it a variance (the gauge's held
// coordinates have none). Held coordinates stay at their value and are not in theta.
#pragma once

#include "uwb/calibration/map_refiner.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <utility>
#include <cstdint>
#include <vector>

namespace uwb::calibration::detail {

// Where each estimated quantity sits in theta, the one place that knows it: the free position
// coordinates anchor by anchor, axis by axis, then one range offset per anchor. It also maps
// theta to the joint layout of Result::joint_covariance (3 position coordinates per anchor, then
// one offset per anchor). pack() and unpack() go between theta and any per-anchor storage, given
// as accessors: position(i, k) and offset(i) to read, position(i, k, v) and offset(i, v) to write.
struct ThetaLayout {
  std::vector<std::array<int, 3>> position;  // per anchor and axis: index into theta, or -1 (held)
  int positions = 0;                         // free position coordinates

  std::size_t anchors() const { return position.size(); }
  int size() const { return positions + static_cast<int>(anchors()); }
  int offset(std::size_t i) const { return positions + static_cast<int>(i); }
  int at(std::size_t i, int axis) const { return position[i][static_cast<std::size_t>(axis)]; }
  bool any_free(std::size_t i) const { return at(i, 0) >= 0 || at(i, 1) >= 0 || at(i, 2) >= 0; }

  // (theta index, joint index) of every free position coordinate, and of the offsets of the
  // anchors `with_offset` marks (all of them when it is empty).
  std::vector<std::pair<int, int>> joint_pairs(const std::vector<bool>& with_offset = {}) const;

  template <class Position, class Offset>
  Eigen::VectorXd pack(Position position_of, Offset offset_of) const {
    Eigen::VectorXd theta(size());
    for (std::size_t i = 0; i < anchors(); ++i) {
      for (int k = 0; k < 3; ++k)
        if (at(i, k) >= 0) theta(at(i, k)) = position_of(i, k);
      theta(offset(i)) = offset_of(i);
    }
    return theta;
  }
  template <class Position, class Offset>
  void unpack(const Eigen::VectorXd& theta, Position set_position, Offset set_offset) const {
    for (std::size_t i = 0; i < anchors(); ++i) {
      for (int k = 0; k < 3; ++k)
        if (at(i, k) >= 0) set_position(i, k, theta(at(i, k)));
      set_offset(i, theta(offset(i)));
    }
  }
};

struct MapBelief {
  std::vector<AnchorEstimate> anchors;           // positions (held and free), ids, is_fixed
  ThetaLayout layout;
  Eigen::VectorXd offset;                        // per anchor
  Eigen::MatrixXd cov;                           // over theta
  std::vector<bool> offset_known;                // the map estimated it (else the refiner's prior)
  double stamp_s = 0.0;

  int size() const { return layout.size(); }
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
// The covariance in Result::joint_covariance's layout (held coordinates 0).
Eigen::MatrixXd joint_covariance(const MapBelief& belief);

}  // namespace uwb::calibration::detail
