// The deployment file's security: section: defaults from a keys folder, explicit files, the
// participant -> identity mapping, and one-line errors naming the key; the Fast DDS properties a
// participant gets from it.
#include <filesystem>

#include <gtest/gtest.h>

#include "process.hpp"
#include "uwb/config/deployment.hpp"
#include "uwb/dds/participant.hpp"
#include "uwb/dds/security.hpp"

namespace {
namespace cfg = uwb::config;

const char* kAnchors = "anchors:\n  - id: 1\n  - id: 2\n  - id: 3\n";

// A keys folder laid out like make_security.sh's, with empty files (the loader checks presence;
// Fast DDS checks contents).
struct FakeKeys {
  uwb::test::TempDir dir{"sec_cfg"};
  FakeKeys() {
    for (const char* sub : {"keys/bridge", "keys/calibrator", "other"})
      std::filesystem::create_directories(dir.file(sub));
    dir.write("keys/ca.cert.pem", "");
    dir.write("keys/governance.p7s", "");
    for (const char* id : {"bridge", "calibrator"}) {
      for (const char* f : {"cert.pem", "key.pem", "permissions.p7s"})
        dir.write(std::string("keys/") + id + "/" + f, "");
    }
    dir.write("other/ca2.pem", "");
    dir.write("other/loc.pem", "");
    dir.write("other/loc.key", "");
    dir.write("other/loc.p7s", "");
  }
  cfg::Deployment parse(const std::string& security) const {
    return cfg::parse_deployment(std::string(kAnchors) + "security:\n" + security, "d.yaml", dir.path());
  }
  std::string error(const std::string& security) const {
    try {
      parse(security);
    } catch (const cfg::ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  }
};

TEST(SecurityConfig, AbsentSectionMeansOff) {
  const cfg::Deployment d = cfg::parse_deployment(kAnchors, "d.yaml", "/tmp");
  EXPECT_FALSE(d.security.has_value());
}

TEST(SecurityConfig, KeysFolderGivesTheDefaultIdentities) {
  FakeKeys k;
  const cfg::Deployment d = k.parse("  keys: keys\n");
  ASSERT_TRUE(d.security);
  EXPECT_EQ(d.security->identity_ca, k.dir.file("keys/ca.cert.pem"));
  EXPECT_EQ(d.security->permissions_ca, d.security->identity_ca);
  EXPECT_EQ(d.security->governance, k.dir.file("keys/governance.p7s"));
  const cfg::SecurityFiles f = cfg::security_files(*d.security, "uwb_bridge");
  EXPECT_EQ(f.identity.certificate, k.dir.file("keys/bridge/cert.pem"));
  EXPECT_EQ(f.identity.private_key, k.dir.file("keys/bridge/key.pem"));
  EXPECT_EQ(f.identity.permissions, k.dir.file("keys/bridge/permissions.p7s"));
  EXPECT_EQ(cfg::default_security_identities().at("uwb_ctl"), "operator");
  EXPECT_EQ(cfg::default_security_identities().at("uwb_launch"), "monitor");
}

TEST(SecurityConfig, EnabledFalseKeepsTheSectionOff) {
  FakeKeys k;
  EXPECT_FALSE(k.parse("  enabled: false\n  keys: nowhere\n").security.has_value());
}

TEST(SecurityConfig, ExplicitFilesAndMappingOverrideTheDefaults) {
  FakeKeys k;
  const cfg::Deployment d = k.parse(
      "  keys: keys\n  permissions_ca: other/ca2.pem\n"
      "  identities:\n    uwb_localizer: {certificate: other/loc.pem, private_key: other/loc.key, permissions: other/loc.p7s}\n"
      "    my_app: calibrator\n");
  ASSERT_TRUE(d.security);
  EXPECT_EQ(d.security->permissions_ca, k.dir.file("other/ca2.pem"));
  const cfg::SecurityFiles loc = cfg::security_files(*d.security, "uwb_localizer");
  EXPECT_EQ(loc.identity.private_key, k.dir.file("other/loc.key"));
  EXPECT_EQ(loc.permissions_ca, k.dir.file("other/ca2.pem"));
  EXPECT_EQ(cfg::security_files(*d.security, "my_app").identity.certificate, k.dir.file("keys/calibrator/cert.pem"));
}

TEST(SecurityConfig, ErrorsNameTheFileAndTheKey) {
  FakeKeys k;
  EXPECT_EQ(k.error("  keys: nowhere\n").rfind("d.yaml: security.keys: no such folder: ", 0), 0u) << k.error("  keys: nowhere\n");
  EXPECT_EQ(k.error("  keys: keys\n  governance: gov.p7s\n").rfind("d.yaml: security.governance: no such file: ", 0), 0u);
  EXPECT_EQ(k.error("  identity_ca: other/ca2.pem\n"), "d.yaml: security.governance: missing (give it, or security.keys)");
  EXPECT_EQ(k.error("  keys: keys\n  keyz: 1\n"), "d.yaml: security.keyz: unknown key (did you mean keys?)");
  EXPECT_EQ(k.error("  keys: keys\n  identities: {uwb_bridge: {certificate: a, private_key: b, permisions: c}}\n"),
            "d.yaml: security.identities.uwb_bridge.permisions: unknown key (did you mean permissions?)");
  EXPECT_EQ(k.error("  keys: keys\n  enabled: maybe\n"), "d.yaml: security.enabled: expected true or false, got 'maybe'");
  EXPECT_EQ(k.error("  keys: keys\n  identities: [a, b]\n"),
            "d.yaml: security.identities: expected a mapping participant name -> identity");
  EXPECT_EQ(k.error("  keys: keys\n  identities: {uwb_bridge: {certificate: a.pem}}\n"),
            "d.yaml: security.identities.uwb_bridge.private_key: missing");
  EXPECT_EQ(k.error("  keys: keys\n  identities: {uwb_bridge: ../x}\n"),
            "d.yaml: security.identities.uwb_bridge: expected the name of a folder under security.keys, got '../x'");
  EXPECT_EQ(k.error("  - keys\n"), "d.yaml: security: expected a mapping (keys:, identities:, ...)");
}

TEST(SecurityConfig, IdentityFilesAreCheckedWhenAParticipantAsks) {
  FakeKeys k;
  const cfg::Deployment d = k.parse("  keys: keys\n");  // the localizer's folder is not on this machine
  try {
    cfg::security_files(*d.security, "uwb_localizer");
    FAIL() << "a missing certificate must be refused";
  } catch (const cfg::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("d.yaml: security.identities.uwb_localizer.certificate: no such file: ", 0), 0u)
        << e.what();
  }
  try {
    cfg::security_files(*d.security, "uwb_sim");
    FAIL() << "a participant without an identity must be refused";
  } catch (const cfg::ConfigError& e) {
    EXPECT_STREQ(e.what(), "d.yaml: security.identities: no identity for participant 'uwb_sim'");
  }
}

TEST(SecurityConfig, ParticipantOptionsCarryTheFastDdsProperties) {
  FakeKeys k;
  const cfg::Deployment d = k.parse("  keys: keys\n");
  const uwb::dds::ParticipantOptions o = uwb::dds::participant_options(d, "uwb_calibrator");
  ASSERT_TRUE(o.security);
  std::map<std::string, std::string> props;
  for (const auto& [name, value] : uwb::dds::security_properties(*o.security)) props[name] = value;
  EXPECT_EQ(props["dds.sec.auth.plugin"], "builtin.PKI-DH");
  EXPECT_EQ(props["dds.sec.access.plugin"], "builtin.Access-Permissions");
  EXPECT_EQ(props["dds.sec.crypto.plugin"], "builtin.AES-GCM-GMAC");
  EXPECT_EQ(props["dds.sec.auth.builtin.PKI-DH.identity_certificate"], "file://" + k.dir.file("keys/calibrator/cert.pem"));
  EXPECT_EQ(props["dds.sec.auth.builtin.PKI-DH.private_key"], "file://" + k.dir.file("keys/calibrator/key.pem"));
  EXPECT_EQ(props["dds.sec.auth.builtin.PKI-DH.identity_ca"], "file://" + k.dir.file("keys/ca.cert.pem"));
  EXPECT_EQ(props["dds.sec.access.builtin.Access-Permissions.permissions_ca"], "file://" + k.dir.file("keys/ca.cert.pem"));
  EXPECT_EQ(props["dds.sec.access.builtin.Access-Permissions.governance"], "file://" + k.dir.file("keys/governance.p7s"));
  EXPECT_EQ(props["dds.sec.access.builtin.Access-Permissions.permissions"],
            "file://" + k.dir.file("keys/calibrator/permissions.p7s"));
  EXPECT_FALSE(uwb::dds::participant_options(cfg::parse_deployment(kAnchors, "d.yaml", "/tmp"), "uwb_bridge").security);
}

}  // namespace
