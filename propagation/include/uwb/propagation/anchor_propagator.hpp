// Odometry propagation of a calibrated anchor map between calibrations, and the trigger that asks
// for the next calibration when the propagated uncertainty gets too large. Planar (x, y; each
// anchor's z and its variance are kept from the calibration).
//
// Model. Each anchor rides on a robot whose odometry gives displacements in an odometry frame.
// All robots share one heading reference (a common odometry/world frame: robots started from a
// surveyed formation, a shared SLAM map, or IMU yaw against magnetic north), so one unknown angle
// b takes odometry into the map frame. Per-robot unknown headings are NOT observable from one
// calibration interval (2 equations per anchor against 2 unknowns per anchor plus the map
// frame's own motion), hence the shared reference. b is estimated at every calibration after
// the first (see heading_fit.hpp) and carried to the next map frame; until then it is unknown,
// and a displacement D then only says the anchor is somewhere on a circle of radius |D| (the
// covariance below covers that exactly: E[R(b) D] = 0, Cov = |D|^2/2 I).
//
// Between calibrations, with p_i and P_i the calibrated xy and covariance of anchor i, D_i and Q_i
// the summed odometry displacement and covariance since, and b ~ N(heading, sigma^2):
//   q_i = p_i + E[R(b)] D_i
//   Cov(q_i, q_j) = [i == j] (P_i + E[R Q_i R^T] + s^2 E[R D_i D_i^T R^T])
//                   + E[R D_i D_j^T R^T] - E[R] D_i D_j^T E[R]^T       (s: odometry scale error)
// and the result is moved into the map frame of the propagated positions (the gauge: anchor 0 at
// the origin, anchor 1 on +x, anchor 2 at +y) with its covariance.
//
// Every input is plain data from a message (AnchorMap anchors, nav_msgs/Odometry poses via
// increment_between), so a DDS participant only forwards messages. Not thread-safe.
#pragma once

#include "uwb/propagation/odometry.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace uwb::propagation {

struct PropagatorOptions {
  double scale_sigma = 0.02;              // 1-sigma relative error of odometry distances
  double heading_drift_sigma_rad = 0.01;  // drift of the shared heading per calibration interval
  double trigger_sigma_m = 0.15;          // recalibrate when an anchor's largest 1-sigma axis in
                                          // the map frame passes this
};

// Empty when usable, else the reason.
std::string validate(const PropagatorOptions& options);

struct AnchorState {
  std::uint16_t id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();    // map frame, metres
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // map frame, m^2
};

class AnchorPropagator {
 public:
  // Throws std::invalid_argument with validate()'s reason on bad options.
  explicit AnchorPropagator(PropagatorOptions options = {});

  const PropagatorOptions& options() const { return options_; }

  // A new calibrated map (map frame, calibration order). Resets the odometry sums; when the
  // previous map had the same anchors, first estimates the heading from the two maps and the
  // odometry in between. Returns an empty string when taken, else why not (fewer than 3 anchors,
  // duplicate ids, non-finite values, a degenerate geometry); the state is then unchanged.
  std::string on_calibration(const std::vector<AnchorState>& map);

  // One robot's odometry increment. Empty string when taken; else why not (no map yet, unknown
  // anchor id, non-finite values, covariance not symmetric positive semi-definite).
  std::string on_odometry(const OdometryIncrement& increment);

  bool has_map() const { return !map_.empty(); }

  // The propagated map: calibration order, map frame of the propagated positions, covariance.
  // Empty without a map. Falls back on the last calibration's frame when the propagated anchors
  // 0..2 became degenerate (so it never throws).
  std::vector<AnchorState> propagated() const;

  // Largest 1-sigma axis (metres) of any anchor's propagated xy covariance; +inf without a map.
  double max_sigma_m() const;
  // max_sigma_m() > options().trigger_sigma_m (true without a map).
  bool recalibration_due() const;

  bool heading_known() const { return heading_known_; }
  double heading_rad() const { return heading_; }              // odometry -> current map frame
  double heading_sigma_rad() const { return heading_sigma_; }  // +inf while unknown
  // Odometry summed since the last calibration, per anchor (calibration order).
  const std::vector<Eigen::Vector2d>& displacements() const { return displacement_; }

 private:
  double heading_variance() const;
  void refresh() const;

  PropagatorOptions options_;
  std::vector<AnchorState> map_;
  std::vector<Eigen::Vector2d> displacement_;
  std::vector<Eigen::Matrix2d> odometry_covariance_;
  bool heading_known_ = false;
  double heading_ = 0.0;
  double heading_sigma_;
  mutable bool dirty_ = true;
  mutable std::vector<AnchorState> propagated_;
  mutable double max_sigma_ = 0.0;
};

}  // namespace uwb::propagation
