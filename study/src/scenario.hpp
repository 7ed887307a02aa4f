// The worlds of the study: the TIERS 2020 paper's simulation (4 anchors on drifting robots,
// 3 tags inside their hull), with clean line-of-sight ranging or DWM1001-like errors.
#pragma once

#include <uwb/sim/world.hpp>

#include <cstdint>
#include <string>

namespace uwb::study {

enum class Case {
  Clean,      // LOS: sigma 4 cm, 1 cm truncation, no offset, no NLOS, no dropouts
  Realistic,  // real DWM1001 rounds (sim::dwm1001_tiers_corrected_model, fitted to the TIERS and
              // LIAS data): per-device offsets +0.011 +- 0.055 m drawn per run (the TIERS raw
              // +0.19 m after the bridge's -0.3574 m a pair), per-pair errors of 0.07 m that hold
              // while the formation does, pair-level NLOS (8 % +0.15..0.7 m, 1 % +0.5..3 m),
              // samples 2.5 cm, 1 cm truncation, 1 % dropouts
};

const char* to_string(Case c);

inline constexpr double kStepSeconds = 0.5;   // world step period
inline constexpr double kAnchorHeight = 0.3;  // antennas on the robots
inline constexpr double kTagHeight = 1.0;
inline constexpr double kTagSigma = 0.05;     // tag <-> anchor range noise (both cases)
inline constexpr int kMeasurementsPerPair = 5;

// The world of one run; `seed` gives trajectories, measurements and the site offset.
sim::WorldConfig make_world(Case c, std::uint64_t seed);

// The standard deviation of one reported pair mean (kMeasurementsPerPair samples) at distance d,
// with the pair's systematic error: what the calibration CRLB is built from.
double pair_mean_sigma(const sim::WorldConfig& world, double distance_m);

}  // namespace uwb::study
