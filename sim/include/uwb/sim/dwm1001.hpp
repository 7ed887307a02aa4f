// The dwm1001 ranging model: what real DWM1001/DW1000 ranges do, fitted to the public data sets
// with motion-capture truth (docs/real_ranges.md, scripts/fit_range_model.py):
//
//   measured(i, j) = d_ij + o_i + o_j + e_ij(t) + NLOS_ij(t) + noise, truncated to 1 cm (TIERS)
//
// - o_i: the device's offset (antenna delay), o_i = device_offset_mean + device_offset_sd * z_i,
//   z_i ~ N(0, 1) drawn once per device and run (a deployment). TIERS raw ranges: per-node
//   offsets +0.13..+0.27 m, mean +0.19 m, SD 0.054 m; LIAS per-anchor SD 0.062 m.
// - e_ij: the pair's systematic error, SD pair_sigma (TIERS 0.082 m, LIAS 0.053 m: 0.07 m),
//   fixed while the pair's geometry holds, an AR(1) process in how far the pair's relative
//   position (distance and bearing) moved (pair_errors.hpp).
// - NLOS_ij: a pair-level tail, re-drawn with the same process: a share of pairs +0.15..+0.7 m
//   long (TIERS: 3 of 21 pairs +0.15..+0.26 m beyond the core, where a 0.08 m Gaussian core
//   explains about one), a rarer share +0.5..+3 m.
// - noise: the samples of one pair spread 2-3 cm (median sample SD TIERS 0.027 m, LIAS 0.020 m).
//
// The World draws one z_i per device and uses it in both links an anchor takes part in (TIERS
// rounds and tag ranges): the firmware sets a constant antenna-delay value (the TIERS firmware
// none, hence +0.36 m per pair, which the bridge's devices[].range_offset -0.3574 removes; PANS
// the factory value), so the mean differs by firmware while a device's own deviation is its
// hardware's, the same in both.
#pragma once

#include "uwb/sim/ranging.hpp"

#include <optional>
#include <string_view>

namespace uwb::sim {

// The TIERS firmware's constant antenna-delay correction that the demo's bridge applies to every
// anchor range (deploy/demo.yaml devices[].range_offset: -0.3574).
inline constexpr double kTiersRangeCorrection = -0.3574;

// Anchor <-> anchor rounds of the TIERS autocalibration firmware, raw (before the bridge's
// correction): offsets +0.19 +- 0.055 m per device, pair error 0.07 m, 1 cm truncation.
RangingModel dwm1001_tiers_model();

// Tag <-> anchor ranges of Decawave PANS (LIAS: pairs +0.05..+0.32 m, mean +0.176 m: +0.088 m
// per device, SD 0.062 m; pair error 0.053 m; samples 2 cm; millimetres).
RangingModel dwm1001_pans_model();

// The same as a deployment sees the TIERS rounds after the bridge's constant correction: the
// per-device mean becomes +0.19 - 0.3574 / 2 = +0.011 m (a common remainder of +0.02 m a pair).
RangingModel dwm1001_tiers_corrected_model();

}  // namespace uwb::sim
