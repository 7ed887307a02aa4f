#include "uwb/sim/pair_errors.hpp"

#include <cmath>

namespace uwb::sim {

PairErrors::PairErrors(const RangingModel& model, std::size_t pairs, uint64_t seed)
    : model_(model), states_(pairs), rng_(seed) {}

double PairErrors::draw_nlos() {
  const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng_);
  if (u < model_.pair_far_nlos_fraction) {
    return std::uniform_real_distribution<double>(model_.pair_far_nlos_min, model_.pair_far_nlos_max)(rng_);
  }
  if (u < model_.pair_far_nlos_fraction + model_.pair_nlos_fraction) {
    return std::uniform_real_distribution<double>(model_.pair_nlos_min, model_.pair_nlos_max)(rng_);
  }
  return 0.0;
}

double PairErrors::measure(std::size_t pair, const Eigen::Vector3d& relative) {
  State& s = states_.at(pair);
  if (!model_.has_pair_errors()) return 0.0;
  std::normal_distribution<double> core(0.0, model_.pair_sigma);
  if (!s.drawn) {
    s.drawn = true;
    s.relative = relative;
    s.core = model_.pair_sigma > 0.0 ? core(rng_) : 0.0;
    s.nlos = draw_nlos();
    return s.core + s.nlos;
  }
  const double moved = (relative - s.relative).norm();
  s.relative = relative;
  if (moved == 0.0) return s.core + s.nlos;  // the geometry holds: the error too
  const double rho = std::exp(-moved / model_.pair_correlation_m);
  if (model_.pair_sigma > 0.0) s.core = rho * s.core + std::sqrt(1.0 - rho * rho) * core(rng_);
  if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) >= rho) s.nlos = draw_nlos();
  return s.core + s.nlos;
}

}  // namespace uwb::sim
