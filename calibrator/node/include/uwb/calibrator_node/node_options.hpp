// The calibrator's libraries configured from the deployment file.
#pragma once

#include <vector>

#include "uwb/calibration/calibrator.hpp"
#include "uwb/calibrator_node/coordinator.hpp"
#include "uwb/config/deployment.hpp"

namespace uwb::calibrator_node {

// The deployment's anchors and calibrator: section as the round solver wants them.
std::vector<calibration::AnchorSpec> anchor_specs(const config::Deployment& deployment);
calibration::Options calibration_options(const config::Deployment& deployment);
// The coordinator's periods and timeouts (calibrator:, and the anchor count).
CoordinatorOptions coordinator_options(const config::Deployment& deployment);

// What DONE says of a solved round: the pairs discounted as NLOS, the range offsets, the notes.
std::string done_note(const calibration::Result& result);

}  // namespace uwb::calibrator_node
