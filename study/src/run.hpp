// One run of one method: the world stepped `steps` times, calibrations when the method says,
// every tag fixed at every step against the newest (possibly stale or propagated) map, and the
// errors against ground truth in the gauge frame of the anchors' truth at that step.
#pragma once

#include "method.hpp"
#include "scenario.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace uwb::study {

struct RunOptions {
  int steps = 1000;
  int period_steps = 10;             // Paper, Robust
  double odometry_sigma_m = 0.01;    // per step and axis, white
  double odometry_scale_error = 0.02;  // per robot, uniform in +-this (a calibration error of the wheels)
  bool robust_estimate_bias = true;    // Robust, None, Odometry: solve the site's range offset
};

// Samples of one run (or several appended).
struct Samples {
  std::vector<double> anchor_error_m;  // per non-origin anchor per step: |map xy - truth xy|
  std::vector<double> anchor_sq_all;   // per step: mean over ALL anchors of |err|^2 (as the CRLB's)
  std::vector<double> anchor_crlb_m2;  // per step: crlb rms_per_anchor^2 of a calibration now
  std::vector<double> tag_error_m;     // per tag per step with a fix: |fix xy - truth xy|
  std::vector<double> tag_crlb_m2;     // per tag per step with a fix: CRLB trace, exact anchors
  std::vector<double> step_tag_error_m;  // per step: mean tag error (NaN when no tag had a fix)
  std::vector<double> step_anchor_error_m;  // per step: mean anchor error (non-origin anchors)
  long calibrations = 0;         // successful
  long failed_calibrations = 0;  // refused by the calibrator (the old map stays)
  std::map<std::string, long> refusal_reasons;
  long fixes = 0;
  long fix_failures = 0;
  double simulated_s = 0.0;
  void append(const Samples& other);
};

// seed: the run's own seed (the world, the odometry noise). Throws std::runtime_error on an
// internal inconsistency (e.g. a gauge that disagrees with the calibrator's).
Samples run_method(Case c, const MethodSpec& method, std::uint64_t seed, const RunOptions& options);

}  // namespace uwb::study
