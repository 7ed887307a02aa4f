// DeviceSettings from the deployment file (target uwb_bridge_config, which links uwb_config).
#pragma once

#include <vector>

#include "uwb/bridge/device_settings.hpp"
#include "uwb/config/deployment.hpp"

namespace uwb::bridge {

// One device entry: protocol, role, id, range correction, and for tiers-autocal the anchor ids in
// `anchors` order and calibrator.round_timeout_s as the round timeout.
DeviceSettings device_settings(const config::Deployment& deployment, const config::DeviceConfig& device);
// All of `devices:`, in file order.
std::vector<DeviceSettings> device_settings(const config::Deployment& deployment);

}  // namespace uwb::bridge
