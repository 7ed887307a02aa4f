#include "uwb/sim/dwm1001.hpp"

namespace uwb::sim {

namespace {

// What both firmwares share: the pair-level error process and its tail.
RangingModel dwm1001_common() {
  RangingModel m;
  m.sigma = 0.025;  // within-pair sample SD: median 0.027 m (TIERS), 0.020 m (LIAS)
  m.sigma_per_m = 0.0;
  m.offset = 0.0;
  m.bias_per_m = 0.0;
  m.nlos_probability = 0.0;  // NLOS belongs to the pair's geometry here, not to one measurement
  m.dropout_probability = 0.0;
  m.pair_correlation_m = 0.5;  // a turn or move of half a metre of the pair's relative position
  m.pair_nlos_min = 0.15;
  m.pair_nlos_max = 0.7;
  m.pair_far_nlos_min = 0.5;
  m.pair_far_nlos_max = 3.0;
  return m;
}

}  // namespace

RangingModel dwm1001_tiers_model() {
  RangingModel m = dwm1001_common();
  m.quantum = 0.01;  // the firmware's (int)(m * 100)
  m.device_offset_mean = 0.19;  // TIERS per-node offsets: +0.13..+0.27 m, mean +0.19 m
  m.device_offset_sd = 0.055;   // SD 0.054 m (TIERS), 0.062 m (LIAS), pooled 0.058 m
  m.pair_sigma = 0.07;          // robust core SD: TIERS 0.082 m, LIAS 0.053 m, pooled 0.069 m
  m.pair_nlos_fraction = 0.08;
  m.pair_far_nlos_fraction = 0.01;
  return m;
}

RangingModel dwm1001_pans_model() {
  RangingModel m = dwm1001_common();
  m.quantum = 0.001;  // PANS reports millimetres
  m.sigma = 0.02;
  m.device_offset_mean = 0.088;
  m.device_offset_sd = 0.06;
  m.pair_sigma = 0.053;
  m.pair_nlos_fraction = 0.04;  // LIAS: per-pair RMS 0.062 m over a 0.053 m core: a thinner tail
  m.pair_far_nlos_fraction = 0.005;
  return m;
}

RangingModel dwm1001_tiers_corrected_model() {
  RangingModel m = dwm1001_tiers_model();
  m.device_offset_mean += kTiersRangeCorrection / 2.0;
  return m;
}

}  // namespace uwb::sim
