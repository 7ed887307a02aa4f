// DDS Security on a participant: the Fast DDS 2.9 properties of the builtin plugins (PKI-DH
// authentication, Access-Permissions access control, AES-GCM-GMAC cryptography) with file:// URIs
// of a deployment's security files (uwb/config/security.hpp).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "uwb/config/security.hpp"

namespace uwb::dds {

// (name, value) pairs for DomainParticipantQos::properties(), in the order Fast DDS documents them.
std::vector<std::pair<std::string, std::string>> security_properties(const config::SecurityFiles& files);

}  // namespace uwb::dds
