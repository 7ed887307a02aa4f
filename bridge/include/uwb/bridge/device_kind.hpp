// The device kinds the bridge speaks to: the deployment file's vocabulary (uwb/config/device_kind.hpp),
// named in the bridge's namespace.
#pragma once

#include "uwb/config/device_kind.hpp"

namespace uwb::bridge {

using config::DeviceRole;
using config::Protocol;
using config::to_string;

}  // namespace uwb::bridge
