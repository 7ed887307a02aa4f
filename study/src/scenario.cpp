#include "scenario.hpp"

#include <uwb/sim/dwm1001.hpp>

#include <cmath>
#include <vector>

namespace uwb::study {

const char* to_string(Case c) { return c == Case::Clean ? "clean" : "realistic"; }

sim::WorldConfig make_world(Case c, std::uint64_t seed) {
  sim::WorldConfig w;
  w.seed = seed;
  w.step_s = kStepSeconds;
  // Large enough that no robot reaches a face in 1000 steps: reflections would fold the formation.
  w.area.min = Eigen::Vector3d(-40.0, -40.0, 0.0);
  w.area.max = Eigen::Vector3d(140.0, 140.0, 2.0);
  // A formation heading the same way (the paper's constant direction), each robot with a slightly
  // different velocity and its own uniform noise: at most 0.05 + 0.04 < 0.1 m per step and axis.
  const Eigen::Vector3d start[4] = {{0.0, 0.0, kAnchorHeight}, {8.0, 0.0, kAnchorHeight},
                                    {8.0, 6.0, kAnchorHeight}, {0.0, 6.0, kAnchorHeight}};
  const Eigen::Vector3d velocity[4] = {{0.10, 0.030, 0.0}, {0.104, 0.026, 0.0},
                                       {0.097, 0.034, 0.0}, {0.101, 0.031, 0.0}};
  for (int i = 0; i < 4; ++i) {
    sim::EntityConfig a;
    a.id = static_cast<std::uint16_t>(i + 1);
    a.position = start[i];
    a.motion.kind = sim::MotionKind::Paper;
    a.motion.velocity = velocity[i];
    a.motion.noise = 0.04;
    a.motion.max_step = 0.1;
    w.anchors.push_back(a);
  }
  const Eigen::Vector3d tags[3] = {{2.5, 2.0, kTagHeight}, {5.5, 4.0, kTagHeight}, {4.0, 3.0, kTagHeight}};
  const std::vector<Eigen::Vector3d> corners(start, start + 4);
  for (int i = 0; i < 3; ++i) {
    sim::EntityConfig t;
    t.id = static_cast<std::uint16_t>(0x1A01 + i);
    t.position = tags[i];
    t.motion.kind = sim::MotionKind::InHull;
    t.motion.noise = 0.01;
    t.motion.weights = sim::hull_weights(corners, tags[i]).value();  // inside by construction
    w.tags.push_back(t);
  }
  sim::RangingModel& r = w.anchor_ranging;
  r.quantum = 0.01;
  if (c == Case::Clean) {
    r.sigma = 0.04;
  } else {
    r = sim::dwm1001_tiers_corrected_model();  // the devices' offsets are drawn by the world
    r.dropout_probability = 0.01;
  }
  w.tag_ranging.sigma = kTagSigma;
  w.tag_ranging.quantum = 0.001;
  return w;
}

double pair_mean_sigma(const sim::WorldConfig& world, double distance_m) {
  const double sample = world.anchor_ranging.stddev_at(distance_m);
  const double pair = world.anchor_ranging.pair_sigma;
  return std::sqrt(sample * sample / static_cast<double>(kMeasurementsPerPair) + pair * pair);
}

}  // namespace uwb::study
