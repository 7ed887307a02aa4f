#include "uwb/calibrator_node/node_options.hpp"

#include <fmt/format.h>

namespace uwb::calibrator_node {

std::vector<calibration::AnchorSpec> anchor_specs(const config::Deployment& deployment) {
  std::vector<calibration::AnchorSpec> specs;
  for (const auto& a : deployment.anchors) {
    calibration::AnchorSpec s;
    s.id = a.id;
    s.height = a.height;
    s.position = a.position;
    s.fixed = a.fixed;
    specs.push_back(s);
  }
  return specs;
}

calibration::Options calibration_options(const config::Deployment& deployment) {
  calibration::Options o;
  o.method = deployment.calibrator.method == config::CalibrationMethod::Paper ? calibration::Method::Paper
                                                                              : calibration::Method::Robust;
  o.dimensions = deployment.calibrator.dimensions;
  o.estimate_bias = deployment.calibrator.estimate_bias;
  o.systematic_sigma_m = deployment.range_model.systematic_sigma_m;
  o.offset_sigma_m = deployment.range_model.offset_sigma_m;
  o.refuse_ambiguous_outliers = deployment.calibrator.refuse_ambiguous_outliers;
  return o;
}

CoordinatorOptions coordinator_options(const config::Deployment& deployment) {
  CoordinatorOptions o;
  o.period_s = deployment.calibrator.period_s;
  o.round_timeout_s = deployment.calibrator.round_timeout_s;
  o.measurements_per_pair = deployment.calibrator.measurements_per_pair;
  o.odometry_min_interval_s = deployment.calibrator.odometry.min_interval_s;
  o.anchors = deployment.anchors.size();
  return o;
}

std::string done_note(const calibration::Result& result) {
  std::string note;
  if (!result.discounted.empty()) {
    note = fmt::format("{} pair(s) discounted as NLOS:", result.discounted.size());
    for (const auto& d : result.discounted) note += fmt::format(" {}-{} ({:+.2f} m)", d.from, d.to, d.residual_m);
  }
  if (result.bias_estimated) {
    note += fmt::format("{}range bias {:+.3f} m; range offsets:", note.empty() ? "" : "; ", result.bias_m);
    for (const auto& a : result.anchors) note += fmt::format(" {} {:+.3f}", a.id, a.range_offset);
  }
  for (const std::string& n : result.notes) note += (note.empty() ? "" : "; ") + n;  // e.g. the ranges dropped
  return note;
}

}  // namespace uwb::calibrator_node
