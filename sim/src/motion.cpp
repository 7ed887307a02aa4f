#include "uwb/sim/motion.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace uwb::sim {

bool Box::contains(const Eigen::Vector3d& p, double tolerance) const {
  for (int a = 0; a < 3; ++a) {
    if (p[a] < min[a] - tolerance || p[a] > max[a] + tolerance) return false;
  }
  return true;
}

const char* to_string(MotionKind kind) {
  switch (kind) {
    case MotionKind::Static: return "static";
    case MotionKind::Paper: return "paper";
    case MotionKind::RandomWalk: return "random_walk";
    case MotionKind::InHull: return "in_hull";
  }
  return "?";
}

std::optional<MotionKind> motion_kind_from_string(std::string_view name) {
  for (MotionKind k : {MotionKind::Static, MotionKind::Paper, MotionKind::RandomWalk,
                       MotionKind::InHull}) {
    if (name == to_string(k)) return k;
  }
  return std::nullopt;
}

std::string validate(const MotionSpec& spec, std::size_t anchor_count) {
  if (!(spec.noise >= 0.0) || !std::isfinite(spec.noise)) return "noise must be a finite value >= 0";
  if (!(spec.max_step >= 0.0) || !std::isfinite(spec.max_step)) return "max_step must be a finite value >= 0";
  if (!spec.velocity.allFinite()) return "velocity must be finite";
  if (spec.kind == MotionKind::InHull) {
    if (anchor_count == 0) return "in_hull needs anchors";
    if (spec.weights.size() != anchor_count) {
      return "in_hull needs one weight per anchor (" + std::to_string(anchor_count) + "), got " +
             std::to_string(spec.weights.size());
    }
    double sum = 0.0;
    for (double w : spec.weights) {
      if (!(w >= 0.0) || !std::isfinite(w)) return "in_hull weights must be >= 0";
      sum += w;
    }
    if (!(sum > 0.0)) return "in_hull weights must not all be 0";
  }
  return {};
}

namespace {

void normalise(std::vector<double>& w) {
  double sum = 0.0;
  for (double v : w) sum += v;
  for (double& v : w) v /= sum;
}

void place_in_hull(MotionState& state, const std::vector<Eigen::Vector3d>& anchors) {
  double x = 0.0, y = 0.0;
  for (std::size_t i = 0; i < anchors.size() && i < state.weights.size(); ++i) {
    x += state.weights[i] * anchors[i].x();
    y += state.weights[i] * anchors[i].y();
  }
  state.position.x() = x;
  state.position.y() = y;
}

double clamp_step(double v, double max_step) {
  return max_step > 0.0 ? std::clamp(v, -max_step, max_step) : v;
}

// Mirrors a coordinate back into [lo, hi]; returns true when it was reflected.
bool reflect(double& v, double lo, double hi) {
  if (hi <= lo) {
    const bool moved = v != lo;
    v = lo;
    return moved;
  }
  bool reflected = false;
  for (int guard = 0; guard < 4 && (v < lo || v > hi); ++guard) {
    v = v < lo ? 2.0 * lo - v : 2.0 * hi - v;
    reflected = true;
  }
  v = std::clamp(v, lo, hi);
  return reflected;
}

}  // namespace

MotionState initial_state(const MotionSpec& spec, const Eigen::Vector3d& position,
                          const std::vector<Eigen::Vector3d>& anchors) {
  MotionState s;
  s.position = position;
  s.velocity = spec.velocity;
  if (spec.kind == MotionKind::InHull) {
    s.weights = spec.weights;
    normalise(s.weights);
    place_in_hull(s, anchors);
  }
  return s;
}

void advance(const MotionSpec& spec, MotionState& state, double dt, const Box& area,
             const std::vector<Eigen::Vector3d>& anchors, std::mt19937_64& rng) {
  switch (spec.kind) {
    case MotionKind::Static:
      return;
    case MotionKind::Paper:
    case MotionKind::RandomWalk: {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      if (spec.kind == MotionKind::Paper) {
        d = state.velocity * dt;
        if (spec.noise > 0.0) {
          std::uniform_real_distribution<double> u(-spec.noise, spec.noise);
          d.x() += u(rng);
          d.y() += u(rng);
        }
      } else if (spec.noise > 0.0) {
        std::normal_distribution<double> n(0.0, spec.noise);
        d.x() = n(rng);
        d.y() = n(rng);
      }
      for (int a = 0; a < 3; ++a) {
        double v = state.position[a] + clamp_step(d[a], spec.max_step);
        if (reflect(v, area.min[a], area.max[a])) state.velocity[a] = -state.velocity[a];
        state.position[a] = v;
      }
      return;
    }
    case MotionKind::InHull: {
      if (spec.noise > 0.0) {
        std::normal_distribution<double> n(0.0, spec.noise);
        for (double& w : state.weights) w = std::max(0.01, w + n(rng));
        normalise(state.weights);
      }
      place_in_hull(state, anchors);
      return;
    }
  }
}

std::optional<std::vector<double>> hull_weights(const std::vector<Eigen::Vector3d>& anchors,
                                                const Eigen::Vector3d& p) {
  const auto n = static_cast<Eigen::Index>(anchors.size());
  if (n < 3) return std::nullopt;
  // Constraints A w = b: sum w = 1, sum w x = p.x, sum w y = p.y. Closest to uniform u:
  // w = u + A^T (A A^T)^-1 (b - A u).
  Eigen::MatrixXd A(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    A(0, i) = 1.0;
    A(1, i) = anchors[static_cast<std::size_t>(i)].x();
    A(2, i) = anchors[static_cast<std::size_t>(i)].y();
  }
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(n, 1.0 / static_cast<double>(n));
  const Eigen::Vector3d b(1.0, p.x(), p.y());
  const Eigen::Matrix3d AAt = A * A.transpose();
  Eigen::FullPivLU<Eigen::Matrix3d> lu(AAt);
  if (lu.rank() < 3) return std::nullopt;
  const Eigen::VectorXd w = u + A.transpose() * lu.solve(b - A * u);
  std::vector<double> out(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    if (w(i) < -1e-9) return std::nullopt;
    out[static_cast<std::size_t>(i)] = std::max(0.0, w(i));
  }
  return out;
}

}  // namespace uwb::sim
