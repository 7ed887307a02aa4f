// The per-pair error of the dwm1001 model (dwm1001.hpp): what one pair of devices adds to every
// sample it measures, beyond the devices' own offsets. Real ranges carry it (multipath, antenna
// orientation, bodies in the way): it does not average out over a pair's samples, holds while
// the pair stands still, and changes as the robots move and turn.
//
// Each pair has a Gaussian core c and a NLOS excess x (0 for most pairs). Both are drawn when the
// pair is first measured; at every later measurement the change of the pair's relative position
// r = p_b - p_a since the last one (|dr|: distance and bearing alike, since d * dbearing is part
// of it) sets rho = exp(-|dr| / pair_correlation_m), and
//
//   c <- rho * c + sqrt(1 - rho^2) * N(0, pair_sigma^2)     (AR(1): stationary SD pair_sigma)
//   x <- a fresh draw with probability 1 - rho, else kept
//
// so a standing pair keeps its error exactly, a small move changes it a little, and a move much
// longer than pair_correlation_m gives an independent one. The fresh x is far
// (U[pair_far_nlos_min, max]) with pair_far_nlos_fraction, near (U[pair_nlos_min, max]) with
// pair_nlos_fraction, else 0: the share of NLOS pairs at any time is those fractions.
// The world has no robot headings: a robot turning in place does not change its pairs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "uwb/sim/ranging.hpp"

namespace uwb::sim {

class PairErrors {
 public:
  // `pairs` slots, indexed by the caller; own random stream from `seed`.
  PairErrors(const RangingModel& model, std::size_t pairs, uint64_t seed);

  // The pair's error at this measurement (core + NLOS excess), updated from how far
  // `relative` (p_b - p_a, always in the same order for one pair) moved since the last call.
  double measure(std::size_t pair, const Eigen::Vector3d& relative);

  // The current parts of a pair (0 before its first measurement): for tests and ground truth.
  double core(std::size_t pair) const { return states_.at(pair).core; }
  double nlos_excess(std::size_t pair) const { return states_.at(pair).nlos; }

 private:
  struct State {
    bool drawn = false;
    Eigen::Vector3d relative = Eigen::Vector3d::Zero();
    double core = 0.0;
    double nlos = 0.0;
  };
  double draw_nlos();

  RangingModel model_;
  std::vector<State> states_;
  std::mt19937_64 rng_;
};

}  // namespace uwb::sim
