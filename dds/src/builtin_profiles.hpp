// The project's own QoS profiles (qos/uwb_profiles.xml), compiled in at build time so a
// participant needs no file on disk to get the contract's QoS.
#pragma once
#include <string>

namespace uwb::dds {
const std::string& builtin_profiles_xml();
}
