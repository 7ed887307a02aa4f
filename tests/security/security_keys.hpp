// Keys and deployments of the DDS Security tests. The keys are made at test time by
// scripts/make_security.sh: by the ctest fixture (UWB_TEST_SECURITY_DIR names the folder holding
// keys/ and rogue-keys/), or, when the test binary runs alone, once per process into a temporary folder.
// The "rogue" keys are a second, unrelated CA: what an attacker could make for itself.
#pragma once

#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include "process.hpp"
#include "uwb/config/deployment.hpp"
#include "uwb/dds/participant.hpp"

#ifndef UWB_MAKE_SECURITY_SCRIPT
#error "UWB_MAKE_SECURITY_SCRIPT must name scripts/make_security.sh"
#endif

namespace uwb::test::security {

// header.frame_id of everything: also a plaintext marker the capture test looks for.
inline constexpr const char* kNetwork = "uwb-secret-net-7f3a";

inline std::string make_keys(const std::string& dir) {
  const auto [status, out] = uwb::test::run("/bin/bash", {UWB_MAKE_SECURITY_SCRIPT, dir}, std::chrono::seconds(120));
  if (status != 0) throw std::runtime_error("make_security.sh " + dir + " failed: " + out);
  return dir;
}

// $UWB_TEST_SECURITY_DIR/<sub> if set, else keys made once into a temporary folder.
inline std::string keys_from(const std::string& sub, const std::string& tag) {
  if (const char* dir = std::getenv("UWB_TEST_SECURITY_DIR"); dir != nullptr && *dir != '\0')
    return std::string(dir) + "/" + sub;
  static std::unique_ptr<uwb::test::TempDir> legit, rogue;
  auto& slot = tag == "rogue" ? rogue : legit;
  if (!slot) {
    slot = std::make_unique<uwb::test::TempDir>("sec_keys_" + tag);
    make_keys(slot->path());
  }
  return slot->path();
}

inline std::string keys_dir() { return keys_from("keys", "legit"); }
inline std::string rogue_keys_dir() { return keys_from("rogue-keys", "rogue"); }

// Four anchors in the paper's gauge (1 at the origin, 2 on +x, 3 at +y), a 2-D calibrator that
// only calibrates on request or on a published round, a planar localizer. `security` is the
// YAML of the security: section's body (empty: no section), `extra` more top-level keys.
inline std::string deployment_yaml(int domain, const std::string& security, const std::string& extra = "") {
  std::string y = "domain_id: " + std::to_string(domain) +
                  "\nnetwork: " + std::string(kNetwork) + "\nanchors:\n  - id: 1\n  - id: 2\n  - id: 3\n  - id: 4\n"
                  "calibrator:\n  dimensions: 2\n  period_s: 0\n  round_timeout_s: 3\n"
                  "localizer:\n  dimensions: 2\n  tag_height: 0.0\n" + extra;
  if (!security.empty()) y += "security:\n" + security;
  return y;
}

inline std::string keys_section(const std::string& keys) { return "  keys: " + keys + "\n"; }

// The participant options a node named `participant` (uwb_bridge, uwb_ctl, ...) gets from `file`.
// The file's domain_id holds even when the test runs with ROS_DOMAIN_ID set.
inline uwb::dds::ParticipantOptions options_of(const std::string& file, const std::string& participant) {
  const uwb::config::Deployment d = uwb::config::load_deployment(file);
  uwb::dds::ParticipantOptions o = uwb::dds::participant_options(d, participant);
  o.domain_id = d.domain_id;
  return o;
}

// No security at all: what an outsider on the same network runs.
inline uwb::dds::ParticipantOptions unauthenticated(int domain, const std::string& name) {
  uwb::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = name;
  return o;
}

}  // namespace uwb::test::security
