// The recalibration strategies compared by the study.
#pragma once

#include <string>

namespace uwb::study {

enum class Method {
  Paper,     // the paper: seed from anchors 0 and 1, plain least squares, every period_steps
  Robust,    // robust calibrator with bias estimation, every period_steps
  None,      // one robust calibration at step 0, never again
  Odometry,  // robust, at step 0 and whenever the odometry-propagated anchor sigma passes a threshold
};

const char* to_string(Method m);

struct MethodSpec {
  Method method = Method::Robust;
  double trigger_sigma_m = 0.0;  // Odometry only
  bool retry_on_refusal = false;  // Paper, Robust: a refused round is measured again at the next step
  std::string label() const;     // "paper", "robust", "robust, retry", "none", "robust+odometry (sigma > 0.10 m)"
};

}  // namespace uwb::study
