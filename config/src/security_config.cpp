#include "uwb/config/security.hpp"

#include <yaml-cpp/yaml.h>

#include "uwb/config/deployment.hpp"
#include "uwb/config/yaml_reader.hpp"

namespace uwb::config {
namespace {

namespace fs = std::filesystem;

// Error lines read "<file>: security.<key>: <problem>", like the rest of the loader
// (uwb/config/yaml_reader.hpp); the security-specific checks sit on top of the common reader.
class SecurityReader : public YamlReader {
 public:
  using YamlReader::YamlReader;

  // A non-empty string.
  std::string name_of(const YAML::Node& node, const std::string& key) const {
    const std::string s = string(node, key);
    if (s.empty()) fail(key, "must not be empty");
    return s;
  }

  std::string existing_file(const YAML::Node& node, const std::string& key) const {
    const std::string p = path(node, key);
    require_file(p, key);
    return p;
  }

  void require_file(const std::string& p, const std::string& key) const {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
      fail(key, "no such file: " + p + " (scripts/make_security.sh DIR writes the keys)");
  }
};

const KnownKeys kKeys = {"enabled", "keys", "identities", "identity_ca", "permissions_ca", "governance"};
const KnownKeys kIdentityKeys = {"certificate", "private_key", "permissions"};

SecurityIdentityEntry read_identity(const SecurityReader& r, const YAML::Node& node, const std::string& key) {
  SecurityIdentityEntry e;
  if (node.IsScalar()) {
    e.folder = r.name_of(node, key);
    if (e.folder.find('/') != std::string::npos || e.folder == "." || e.folder == "..")
      r.fail(key, "expected the name of a folder under security.keys, got '" + e.folder + "'");
    return e;
  }
  if (!node.IsMap()) r.fail(key, "expected an identity name or {certificate, private_key, permissions}");
  r.check_keys(node, key, kIdentityKeys);
  SecurityIdentity files;
  for (const std::string& k : kIdentityKeys)
    if (!node[k]) r.fail(key + "." + k, "missing");
  files.certificate = r.path(node["certificate"], key + ".certificate");
  files.private_key = r.path(node["private_key"], key + ".private_key");
  files.permissions = r.path(node["permissions"], key + ".permissions");
  e.files = files;
  return e;
}

}  // namespace

const std::map<std::string, std::string>& default_security_identities() {
  static const std::map<std::string, std::string> ids = {
      {"uwb_bridge", "bridge"},   {"uwb_calibrator", "calibrator"}, {"uwb_localizer", "localizer"},
      {"uwb_ctl", "operator"},    {"uwb_launch", "monitor"}};
  return ids;
}

std::optional<SecurityConfig> read_security(const YAML::Node& node, const std::string& name,
                                            const fs::path& base_dir) {
  if (!node) return std::nullopt;
  const SecurityReader r(name, base_dir);
  if (!node.IsMap()) r.fail("security", "expected a mapping (keys:, identities:, ...)");
  r.check_keys(node, "security", kKeys);
  if (node["enabled"] && !r.boolean(node["enabled"], "security.enabled")) return std::nullopt;

  SecurityConfig c;
  c.source = name;
  if (node["keys"]) {
    c.keys = r.path(node["keys"], "security.keys");
    std::error_code ec;
    if (!fs::is_directory(c.keys, ec))
      r.fail("security.keys", "no such folder: " + c.keys + " (scripts/make_security.sh " + c.keys +
                                  " writes it)");
  }
  const auto shared = [&](const char* key, const char* file_in_keys) -> std::string {
    const std::string full = std::string("security.") + key;
    if (node[key]) return r.existing_file(node[key], full);
    if (c.keys.empty()) r.fail(full, "missing (give it, or security.keys)");
    const std::string p = (fs::path(c.keys) / file_in_keys).string();
    r.require_file(p, full);
    return p;
  };
  c.identity_ca = shared("identity_ca", "ca.cert.pem");
  c.permissions_ca = node["permissions_ca"] ? r.existing_file(node["permissions_ca"], "security.permissions_ca")
                                            : c.identity_ca;
  c.governance = shared("governance", "governance.p7s");

  for (const auto& [participant, folder] : default_security_identities())
    c.identities[participant] = SecurityIdentityEntry{folder, std::nullopt};
  if (const YAML::Node ids = node["identities"]) {
    if (!ids.IsMap()) r.fail("security.identities", "expected a mapping participant name -> identity");
    for (const auto& kv : ids) {
      const std::string participant = kv.first.Scalar();
      const std::string key = "security.identities." + participant;
      SecurityIdentityEntry e = read_identity(r, kv.second, key);
      if (!e.files && c.keys.empty()) r.fail(key, "an identity folder needs security.keys");
      c.identities[participant] = e;
    }
  } else if (c.keys.empty()) {
    r.fail("security.identities", "missing (without security.keys every participant needs its files)");
  }
  return c;
}

SecurityFiles security_files(const SecurityConfig& config, const std::string& participant_name) {
  const SecurityReader r(config.source);
  const auto it = config.identities.find(participant_name);
  if (it == config.identities.end())
    r.fail("security.identities", "no identity for participant '" + participant_name + "'");
  const std::string key = "security.identities." + participant_name;
  SecurityFiles f;
  f.identity_ca = config.identity_ca;
  f.permissions_ca = config.permissions_ca;
  f.governance = config.governance;
  if (it->second.files) {
    f.identity = *it->second.files;
  } else {
    const fs::path dir = fs::path(config.keys) / it->second.folder;
    f.identity.certificate = (dir / "cert.pem").string();
    f.identity.private_key = (dir / "key.pem").string();
    f.identity.permissions = (dir / "permissions.p7s").string();
  }
  r.require_file(f.identity.certificate, key + ".certificate");
  r.require_file(f.identity.private_key, key + ".private_key");
  r.require_file(f.identity.permissions, key + ".permissions");
  return f;
}

}  // namespace uwb::config
