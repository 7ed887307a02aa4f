#include "uwb/sim/ranging.hpp"

#include <algorithm>
#include <cmath>

namespace uwb::sim {

namespace {
bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0.0; }
bool probability(double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; }
}  // namespace

std::string validate(const RangingModel& m) {
  if (!finite_nonneg(m.sigma)) return "sigma must be a finite value >= 0";
  if (!finite_nonneg(m.sigma_per_m)) return "sigma_per_m must be a finite value >= 0";
  if (!std::isfinite(m.offset)) return "offset must be finite";
  if (!std::isfinite(m.bias_per_m) || m.bias_per_m <= -1.0) return "bias_per_m must be finite and > -1";
  if (!finite_nonneg(m.quantum)) return "quantum must be a finite value >= 0";
  if (!probability(m.nlos_probability)) return "nlos_probability must be in [0, 1]";
  if (!(std::isfinite(m.nlos_min) && m.nlos_min > 0.0)) return "nlos_min must be > 0 (NLOS is always too long)";
  if (!(std::isfinite(m.nlos_max) && m.nlos_max >= m.nlos_min)) return "nlos_max must be >= nlos_min";
  if (!probability(m.dropout_probability)) return "dropout_probability must be in [0, 1]";
  if (!finite_nonneg(m.max_range)) return "max_range must be a finite value >= 0";
  if (!std::isfinite(m.device_offset_mean)) return "device_offset_mean must be finite";
  if (!finite_nonneg(m.device_offset_sd)) return "device_offset_sd must be a finite value >= 0";
  if (!finite_nonneg(m.pair_sigma)) return "pair_sigma must be a finite value >= 0";
  if (!(std::isfinite(m.pair_correlation_m) && m.pair_correlation_m > 0.0)) return "pair_correlation_m must be > 0";
  if (!probability(m.pair_nlos_fraction)) return "pair_nlos_fraction must be in [0, 1]";
  if (!probability(m.pair_far_nlos_fraction)) return "pair_far_nlos_fraction must be in [0, 1]";
  if (m.pair_nlos_fraction + m.pair_far_nlos_fraction > 1.0) return "pair_nlos_fraction + pair_far_nlos_fraction must be <= 1";
  if (!(std::isfinite(m.pair_nlos_min) && m.pair_nlos_min > 0.0)) return "pair_nlos_min must be > 0 (NLOS is always too long)";
  if (!(std::isfinite(m.pair_nlos_max) && m.pair_nlos_max >= m.pair_nlos_min)) return "pair_nlos_max must be >= pair_nlos_min";
  if (!(std::isfinite(m.pair_far_nlos_min) && m.pair_far_nlos_min > 0.0)) return "pair_far_nlos_min must be > 0";
  if (!(std::isfinite(m.pair_far_nlos_max) && m.pair_far_nlos_max >= m.pair_far_nlos_min)) return "pair_far_nlos_max must be >= pair_far_nlos_min";
  return {};
}

double quantise(double value, double quantum) {
  if (!(quantum > 0.0)) return value;
  const double k = std::floor(value / quantum + 1e-7);
  return k * quantum;
}

namespace {

bool out_of_range(const RangingModel& m, double d) { return m.max_range > 0.0 && d > m.max_range; }

double nlos_excess(const RangingModel& m, std::mt19937_64& rng) {
  if (m.nlos_probability <= 0.0) return 0.0;
  std::bernoulli_distribution is_nlos(m.nlos_probability);
  if (!is_nlos(rng)) return 0.0;
  std::uniform_real_distribution<double> excess(m.nlos_min, m.nlos_max);
  return excess(rng);
}

bool dropped(const RangingModel& m, std::mt19937_64& rng) {
  if (m.dropout_probability <= 0.0) return false;
  std::bernoulli_distribution drop(m.dropout_probability);
  return drop(rng);
}

double noisy(const RangingModel& m, double d, double excess, std::mt19937_64& rng) {
  const double sd = m.stddev_at(d);
  double v = d + m.bias_at(d) + excess;  // excess: NLOS of this measurement plus the link's error
  if (sd > 0.0) {
    std::normal_distribution<double> noise(0.0, sd);
    v += noise(rng);
  }
  return std::max(0.0, v);
}

}  // namespace

std::optional<double> sample_range(const RangingModel& model, double true_distance,
                                   std::mt19937_64& rng, double link_error) {
  if (out_of_range(model, true_distance) || dropped(model, rng)) return std::nullopt;
  const double excess = nlos_excess(model, rng) + link_error;
  return quantise(noisy(model, true_distance, excess, rng), model.quantum);
}

PairStats measure_pair(const RangingModel& model, double true_distance, int samples,
                       std::mt19937_64& rng, double link_error) {
  PairStats out;
  if (samples < 1 || out_of_range(model, true_distance) || dropped(model, rng)) return out;
  const double excess = nlos_excess(model, rng) + link_error;
  double mean = 0.0, m2 = 0.0;  // Welford
  for (int k = 1; k <= samples; ++k) {
    const double v = noisy(model, true_distance, excess, rng);
    const double delta = v - mean;
    mean += delta / static_cast<double>(k);
    m2 += delta * (v - mean);
  }
  const double var = std::max(0.0, m2 / static_cast<double>(samples));
  out.valid = true;
  out.mean = quantise(mean, model.quantum);
  out.sd = quantise(std::sqrt(var), model.quantum);
  out.samples = static_cast<uint16_t>(std::min(samples, 65535));
  return out;
}

}  // namespace uwb::sim
