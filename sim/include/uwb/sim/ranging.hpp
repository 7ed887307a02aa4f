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

  // What real DWM1001/DW1000 ranges add (the dwm1001 model, sim/include/uwb/sim/dwm1001.hpp;
  // all 0 in the simple model). The World holds the state: see device_offsets.hpp and
  // pair_errors.hpp.
  double device_offset_mean = 0.0;  // each device adds o_i = mean + sd * z_i to every range it takes
  double device_offset_sd = 0.0;    //   part in (antenna delay); z_i ~ N(0, 1) once per device and run
  double pair_sigma = 0.0;          // a pair's systematic error (multipath, antenna orientation):
                                    //   N(0, pair_sigma^2), the same for every sample of the pair
  double pair_correlation_m = 0.5;  // ... fixed while the pair's geometry holds, decorrelating as
                                    //   the relative position moves: rho = exp(-|change| / this)
  double pair_nlos_fraction = 0.0;  // share of pairs (at any time) whose geometry adds a NLOS
  double pair_nlos_min = 0.15;      //   excess uniform in [pair_nlos_min, pair_nlos_max] ...
  double pair_nlos_max = 0.7;
  double pair_far_nlos_fraction = 0.0;  // ... and a rarer share with a large one
  double pair_far_nlos_min = 0.5;
  double pair_far_nlos_max = 3.0;
  bool has_pair_errors() const {
    return pair_sigma > 0.0 || pair_nlos_fraction > 0.0 || pair_far_nlos_fraction > 0.0;
  }

  double stddev_at(double distance) const { return sigma + sigma_per_m * distance; }
  double bias_at(double distance) const { return offset + bias_per_m * distance; }
};

// What a device with standard score z (N(0, 1), drawn once per device and run) adds to every
// range of this model it takes part in.
inline double device_offset(const RangingModel& model, double z) {
  return model.device_offset_mean + model.device_offset_sd * z;
}

// Empty when the model is usable, else the reason (e.g. "sigma must be >= 0").
std::string validate(const RangingModel& model);

// Truncates a non-negative value to a multiple of quantum, as the firmware's (int)(m*100) does
// for quantum 0.01. A value a rounding error below a multiple counts as that multiple.
double quantise(double value, double quantum);

// One measurement (noise, bias, NLOS, dropout; clamped at 0; quantised). nullopt = dropout.
// `link_error`: what the devices and the pair add now (their offsets, the pair's systematic
// error and NLOS excess; the World's), added before the noise.
std::optional<double> sample_range(const RangingModel& model, double true_distance,
                                   std::mt19937_64& rng, double link_error = 0.0);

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
                       std::mt19937_64& rng, double link_error = 0.0);

}  // namespace uwb::sim
