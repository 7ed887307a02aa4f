// The paper's set-up as a WorldConfig, shared by the world tests.
#pragma once

#include "uwb/sim/world.hpp"

namespace uwb::sim::testing {

inline WorldConfig paper_world(uint64_t seed) {
  WorldConfig c;
  c.seed = seed;
  c.step_s = 0.5;
  c.area.min = Eigen::Vector3d(-5, -5, 0);
  c.area.max = Eigen::Vector3d(15, 12, 2);
  const Eigen::Vector3d corners[4] = {{0, 0, 0.3}, {8, 0, 0.3}, {8, 6, 0.3}, {0, 6, 0.3}};
  const Eigen::Vector3d dirs[4] = {{0.08, 0.02, 0}, {0.1, -0.02, 0}, {0.06, 0.04, 0}, {0.08, 0, 0}};
  for (int i = 0; i < 4; ++i) {
    EntityConfig a;
    a.id = static_cast<uint16_t>(i + 1);
    a.position = corners[i];
    a.motion.kind = MotionKind::Paper;
    a.motion.velocity = dirs[i];
    a.motion.noise = 0.03;
    a.motion.max_step = 0.1;
    c.anchors.push_back(a);
  }
  const std::vector<double> w[3] = {{0.4, 0.2, 0.2, 0.2}, {0.1, 0.5, 0.2, 0.2}, {0.25, 0.25, 0.25, 0.25}};
  for (int i = 0; i < 3; ++i) {
    EntityConfig t;
    t.id = static_cast<uint16_t>(0x1001 + i);
    t.position = Eigen::Vector3d(0, 0, 1.0);
    t.motion.kind = MotionKind::InHull;
    t.motion.weights = w[i];
    t.motion.noise = 0.01;
    c.tags.push_back(t);
  }
  c.anchor_ranging.sigma = 0.04;
  c.anchor_ranging.nlos_probability = 0.05;
  c.anchor_ranging.dropout_probability = 0.02;
  c.tag_ranging.sigma = 0.05;
  c.tag_ranging.quantum = 0.001;
  return c;
}

}  // namespace uwb::sim::testing
