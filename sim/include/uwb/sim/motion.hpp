// Motion models of the simulated world: how an anchor (on a robot) or a tag moves per step.
#pragma once

#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace uwb::sim {

// The area everything stays in (axis-aligned box, metres).
struct Box {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool contains(const Eigen::Vector3d& p, double tolerance = 1e-9) const;
};

enum class MotionKind {
  Static,      // never moves
  Paper,       // the TIERS paper's robots: a constant direction plus uniform noise, per step
  RandomWalk,  // Gaussian steps in x,y
  InHull,      // a tag kept inside the anchors' hull: a convex combination of the anchor positions
};

const char* to_string(MotionKind kind);
std::optional<MotionKind> motion_kind_from_string(std::string_view name);

struct MotionSpec {
  MotionKind kind = MotionKind::Static;
  // Paper: the constant direction, metres per second (z included; noise is only added in x,y).
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  // Paper: per-axis uniform noise in [-noise, +noise] metres per step, x and y.
  // RandomWalk: per-axis Gaussian sigma in metres per step, x and y.
  // InHull: Gaussian sigma per step of each barycentric weight (0 = fixed weights).
  double noise = 0.0;
  // Paper and RandomWalk: a step's displacement is clamped to [-max_step, +max_step] per axis
  // (the paper's "anchors drift up to +-0.1 m per step"); 0 = no clamp.
  double max_step = 0.1;
  // InHull: barycentric weights over the anchors, in anchor order (normalised on use).
  std::vector<double> weights;
};

// The evolving state of one entity.
struct MotionState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // Paper: flips on an axis at the area's edge
  std::vector<double> weights;                         // InHull: current normalised weights
};

// Checks a spec; returns an empty string when it is usable, else the reason.
// anchor_count is used to check InHull weights.
std::string validate(const MotionSpec& spec, std::size_t anchor_count);

// Initial state of an entity starting at `position`. InHull: the position's x,y come from the
// weights and the anchors; z stays as given.
MotionState initial_state(const MotionSpec& spec, const Eigen::Vector3d& position,
                          const std::vector<Eigen::Vector3d>& anchors);

// One step of dt seconds. The state stays inside `area` (reflected at its faces).
// `anchors` are the anchors' positions after this step (used by InHull).
void advance(const MotionSpec& spec, MotionState& state, double dt, const Box& area,
             const std::vector<Eigen::Vector3d>& anchors, std::mt19937_64& rng);

// Barycentric weights (summing to 1) whose combination of the anchors' x,y is p's x,y, the
// closest to equal weights; nullopt when some weight would be negative (p outside the hull or
// not representable) or the anchors are degenerate.
std::optional<std::vector<double>> hull_weights(const std::vector<Eigen::Vector3d>& anchors,
                                                const Eigen::Vector3d& p);

}  // namespace uwb::sim
