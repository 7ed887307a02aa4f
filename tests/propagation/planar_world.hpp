// A small seeded world for the propagator's tests: robots carrying anchors, a shared odometry
// frame at an unknown heading, calibrations simulated as the truth in the gauge frame plus noise
// of the covariance they report.
#pragma once

#include <uwb/propagation/anchor_propagator.hpp>
#include <uwb/propagation/planar_gauge.hpp>
#include <uwb/propagation/rotation_moments.hpp>

#include <random>
#include <vector>

namespace uwb::propagation::test {

struct PlanarWorld {
  std::mt19937_64 rng;
  std::vector<Eigen::Vector3d> truth;      // world frame
  std::vector<Eigen::Vector2d> velocity;   // per step
  std::vector<double> scale;               // odometry scale factor per robot
  double odometry_heading = 0.0;           // world -> odometry is R(-odometry_heading)
  double odometry_sigma = 0.01;            // per step and axis
  double motion_noise = 0.02;              // per step and axis (true motion, not odometry)
  double calibration_sigma = 0.03;         // per free coordinate

  PlanarWorld(std::uint64_t seed, double scale_sigma) : rng(seed) {
    truth = {{0, 0, 0.3}, {8, 0, 0.3}, {8, 6, 0.3}, {0, 6, 0.3}};
    std::uniform_real_distribution<double> v(-0.04, 0.04), heading(-M_PI, M_PI);
    std::normal_distribution<double> s(0.0, scale_sigma);
    for (std::size_t i = 0; i < truth.size(); ++i) {
      velocity.push_back(Eigen::Vector2d(0.05 + v(rng), 0.02 + v(rng)));
      scale.push_back(1.0 + s(rng));
    }
    odometry_heading = heading(rng);
  }

  // Moves every robot one step; returns each robot's odometry increment.
  std::vector<OdometryIncrement> step() {
    std::normal_distribution<double> motion(0.0, motion_noise), odo(0.0, odometry_sigma);
    std::vector<OdometryIncrement> out;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const Eigen::Vector2d moved = velocity[i] + Eigen::Vector2d(motion(rng), motion(rng));
      truth[i].head<2>() += moved;
      OdometryIncrement inc;
      inc.anchor_id = static_cast<std::uint16_t>(i + 1);
      inc.displacement = scale[i] * (rotation(-odometry_heading) * moved) + Eigen::Vector2d(odo(rng), odo(rng));
      inc.covariance = odometry_sigma * odometry_sigma * Eigen::Matrix2d::Identity();
      out.push_back(inc);
    }
    return out;
  }

  std::vector<Eigen::Vector3d> gauge_truth() const {
    const auto g = planar_gauge(truth);
    std::vector<Eigen::Vector3d> out;
    for (const auto& p : truth) out.push_back(g->apply(p));
    return out;
  }

  // The true heading of the odometry frame in the current gauge frame.
  double true_heading() const {
    const Eigen::Vector2d d = (truth[1] - truth[0]).head<2>();
    return wrap_angle(odometry_heading - std::atan2(d.y(), d.x()));
  }

  // A calibrated map: gauge truth + noise on the free coordinates, with that covariance.
  std::vector<AnchorState> calibrate() {
    std::normal_distribution<double> noise(0.0, calibration_sigma);
    const double v = calibration_sigma * calibration_sigma;
    const auto g = gauge_truth();
    std::vector<AnchorState> map(g.size());
    for (std::size_t i = 0; i < g.size(); ++i) {
      map[i].id = static_cast<std::uint16_t>(i + 1);
      map[i].position = g[i];
      if (i == 0) continue;
      map[i].position.x() += noise(rng);
      map[i].covariance(0, 0) = v;
      if (i == 1) continue;
      map[i].position.y() += noise(rng);
      map[i].covariance(1, 1) = v;
    }
    return map;
  }
};

}  // namespace uwb::propagation::test
