// The ranging model: what a DWM1001 two-way-ranging measurement of a true distance looks like.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>

namespace uwb::sim {

struct RangingModel {
  double sigma = 0.04;        // noise stddev at distance 0, metres
  double sigma_per_m = 0.0;   // stddev grows by this per metre: sigma(d) = sigma + sigma_per_m * d
  double offset = 0.0;        // site-wide constant offset (antenna delay), metres
  double bias_per_m = 0.0;    // distance-dependent bias: bias(d) = offset + bias_per_m * d
  double quantum = 0.01;      // reported values are truncated to a multiple of this (0 = none)
  double nlos_probability = 0.0;  // chance that a link is non-line-of-sight for a measurement
  double nlos_min = 0.3;      // NLOS excess is uniform in [nlos_min, nlos_max] metres, always > 0
  double nlos_max = 3.0;
  double dropout_probability = 0.0;  // chance that a measurement is missing
  double max_range = 0.0;     // beyond this true distance nothing is measured (0 = no limit)

  double stddev_at(double distance) const { return sigma + sigma_per_m * distance; }
  double bias_at(double distance) const { return offset + bias_per_m * distance; }
};

// Empty when the model is usable, else the reason (e.g. "sigma must be >= 0").
std::string validate(const RangingModel& model);

// Truncates a non-negative value to a multiple of quantum, as the firmware's (int)(m*100) does
// for quantum 0.01. A value a rounding error below a multiple counts as that multiple.
double quantise(double value, double quantum);

// One measurement (noise, bias, NLOS, dropout; clamped at 0; quantised). nullopt = dropout.
std::optional<double> sample_range(const RangingModel& model, double true_distance,
                                   std::mt19937_64& rng);

// What the TIERS firmware reports for one ordered anchor pair: `samples` SS-TWR exchanges,
// their mean and population standard deviation (both quantised).
struct PairStats {
  bool valid = false;      // false: no measurement (dropout, out of range, or the diagonal)
  double mean = 0.0;       // metres
  double sd = 0.0;         // metres
  uint16_t samples = 0;
};

// A pair drops out as a whole with dropout_probability; a NLOS link adds one excess to every
// sample of the pair (the obstruction lasts the few milliseconds of the exchange).
PairStats measure_pair(const RangingModel& model, double true_distance, int samples,
                       std::mt19937_64& rng);

}  // namespace uwb::sim
