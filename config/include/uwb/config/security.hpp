// The deployment file's `security:` section: DDS Security (PKI-DH authentication, access control
// with a signed governance and per-identity signed permissions, AES-GCM encryption).
//
//   security:
//     keys: keys                # folder written by scripts/make_security.sh, relative to the file
//     identities:               # optional: participant name -> identity (these are the defaults)
//       uwb_bridge: bridge      # a name: the folder keys/<identity>/ (cert.pem, key.pem, permissions.p7s)
//       uwb_calibrator: {certificate: a.pem, private_key: a.key, permissions: a.p7s}   # or the files
//     identity_ca: keys/ca.cert.pem      # optional overrides of keys/ca.cert.pem,
//     permissions_ca: keys/ca.cert.pem   # keys/ca.cert.pem (defaults to identity_ca)
//     governance: keys/governance.p7s    # and keys/governance.p7s
//     enabled: true             # optional; false keeps the section but runs without security
//
// The shared files (CAs, governance) are checked when the file is loaded; an identity's own files
// only when a participant asks for it, so a machine needs only the private keys of its own nodes.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace YAML {
class Node;
}

namespace uwb::config {

// The files of one identity (absolute paths once loaded).
struct SecurityIdentity {
  std::string certificate;  // X.509 identity certificate, PEM, signed by identity_ca
  std::string private_key;  // its private key, PEM
  std::string permissions;  // S/MIME-signed permissions document (.p7s), signed by permissions_ca
};

// An identity's entry: either a folder name under `keys` or explicit files.
struct SecurityIdentityEntry {
  std::string folder;                    // keys/<folder>/{cert.pem,key.pem,permissions.p7s}
  std::optional<SecurityIdentity> files; // explicit files instead of `folder`
};

struct SecurityConfig {
  std::string source;          // the deployment file, named in error lines
  std::string keys;            // absolute folder, or empty
  std::string identity_ca;     // absolute paths
  std::string permissions_ca;
  std::string governance;
  std::map<std::string, SecurityIdentityEntry> identities;  // by participant name
};

// Everything one participant hands to Fast DDS (absolute paths, all checked to exist).
struct SecurityFiles {
  std::string identity_ca;
  std::string permissions_ca;
  std::string governance;
  SecurityIdentity identity;
};

// Participant names of the project's executables and the identities make_security.sh writes.
const std::map<std::string, std::string>& default_security_identities();

// Parses the `security:` node (absent or `enabled: false`: nullopt). `name` is the file named in
// error lines; relative paths resolve against `base_dir`. Throws ConfigError("<name>: security.<key>: ...").
std::optional<SecurityConfig> read_security(const YAML::Node& node, const std::string& name,
                                            const std::filesystem::path& base_dir);

// The files of participant `participant_name`; throws ConfigError naming the key when it has no
// identity or one of its files is missing.
SecurityFiles security_files(const SecurityConfig& config, const std::string& participant_name);

}  // namespace uwb::config
