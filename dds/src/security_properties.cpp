#include "uwb/dds/security.hpp"

namespace uwb::dds {

std::vector<std::pair<std::string, std::string>> security_properties(const config::SecurityFiles& f) {
  // Fast DDS 2.9 takes "file://" followed by the path (absolute here: "file:///etc/...").
  const auto uri = [](const std::string& path) { return "file://" + path; };
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.identity.certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", uri(f.identity.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", uri(f.identity.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace uwb::dds
