// Unknown keys, in every section of the deployment file and every anchors[]/devices[] entry: one
// line naming the file, the key's path and the nearest known key (issue #26).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "load_error.hpp"
#include "uwb/config/deployment.hpp"
#include "uwb/config/yaml_reader.hpp"

namespace {
using uwb::config::check_keys;
using uwb::config::ConfigError;
using uwb::config::nearest_key;
using uwb::config::parse_deployment;

const char* kAnchors = "anchors:\n  - id: 1\n  - id: 2\n  - id: 3\n";

// The one-line error of kAnchors + `text` read as deploy.yaml, or "(loaded)".
std::string error_of(const std::string& text) {
  const std::string error = uwb::config::testing::load_error(kAnchors + text, "deploy.yaml");
  return error.empty() ? "(loaded)" : error;
}

TEST(UnknownKeys, NearestKeyByEditDistance) {
  const uwb::config::KnownKeys known = {"period_s", "refine_period_s", "state_file"};
  EXPECT_EQ(nearest_key("perod_s", known), "period_s");           // a letter dropped
  EXPECT_EQ(nearest_key("refine_periods", known), "refine_period_s");
  EXPECT_EQ(nearest_key("sate_flie", known), "state_file");       // dropped, and two swapped
  EXPECT_EQ(nearest_key("tag_hieght", {"dimensions", "tag_height"}), "tag_height");
  EXPECT_EQ(nearest_key("x", {}), "");
}

TEST(UnknownKeys, CheckKeysNamesThePath) {
  const YAML::Node n = YAML::Load("{a: 1, bb: 2}");
  EXPECT_NO_THROW(check_keys(n, {"a", "bb", "c"}, "f.yaml", "s"));
  EXPECT_THROW(check_keys(n, {"a", "b"}, "f.yaml", "s"), ConfigError);
  try {
    check_keys(n, {"a", "b"}, "f.yaml", "");
    FAIL() << "bb is not known";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "f.yaml: bb: unknown key (did you mean b?)");
  }
}

// The three typos of the issue, which used to start without a word.
TEST(UnknownKeys, TheIssuesTypos) {
  EXPECT_EQ(error_of("calibrator: {perod_s: 10}\n"),
            "deploy.yaml: calibrator.perod_s: unknown key (did you mean period_s?)");
  EXPECT_EQ(error_of("localizer: {tag_hieght: 1.0}\n"),
            "deploy.yaml: localizer.tag_hieght: unknown key (did you mean tag_height?)");
  EXPECT_EQ(error_of("range_model: {systematic_sigma: 0.05}\n"),
            "deploy.yaml: range_model.systematic_sigma: unknown key (did you mean systematic_sigma_m?)");
}

TEST(UnknownKeys, TopLevel) {
  EXPECT_EQ(error_of("netwrok: net1\n"), "deploy.yaml: netwrok: unknown key (did you mean network?)");
  EXPECT_EQ(error_of("domainid: 3\n"), "deploy.yaml: domainid: unknown key (did you mean domain_id?)");
  EXPECT_EQ(error_of("sim: {seed: 1}\nlaunch: {grace_s: 1}\n").find("unknown key"), std::string::npos)
      << "sim: and launch: are known (their owners check their keys)";
}

TEST(UnknownKeys, AnchorsEntries) {
  try {
    parse_deployment("anchors:\n  - id: 1\n  - id: 2\n  - {id: 3, hieght: 0.3}\n", "deploy.yaml", "/");
    FAIL() << "hieght is not a key of an anchor";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "deploy.yaml: anchors[2].hieght: unknown key (did you mean height?)");
  }
}

TEST(UnknownKeys, DevicesEntries) {
  EXPECT_EQ(error_of("devices:\n  - {port: /dev/a, protocol: pans-tlv, role: tag, id: 7}\n"
                     "  - {port: /dev/b, protocol: pans-tlv, role: tag, id: 8, range_ofset: 0.1}\n"),
            "deploy.yaml: devices[1].range_ofset: unknown key (did you mean range_offset?)");
  EXPECT_EQ(error_of("devices:\n  - {port: /dev/a, protcol: pans-tlv, id: 7}\n"),
            "deploy.yaml: devices[0].protcol: unknown key (did you mean protocol?)")
      << "an unknown key is named before a missing one";
}

TEST(UnknownKeys, Calibrator) {
  EXPECT_EQ(error_of("calibrator: {refine_period: 3}\n"),
            "deploy.yaml: calibrator.refine_period: unknown key (did you mean refine_period_s?)");
  EXPECT_EQ(error_of("calibrator: {refine_period_s: 3, period_s: 10}\n"), "(loaded)");
}

TEST(UnknownKeys, CalibratorOdometry) {
  const std::string robots = "anchors:\n  - {id: 1, odometry_topic: /r1/odom}\n  - id: 2\n  - id: 3\n";
  try {
    parse_deployment(robots + "calibrator:\n  odometry: {trigger_sigma: 0.2}\n", "deploy.yaml", "/");
    FAIL() << "trigger_sigma is not a key of calibrator.odometry";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "deploy.yaml: calibrator.odometry.trigger_sigma: unknown key (did you mean trigger_sigma_m?)");
  }
}

TEST(UnknownKeys, Localizer) {
  EXPECT_EQ(error_of("localizer: {dimension: 2}\n"),
            "deploy.yaml: localizer.dimension: unknown key (did you mean dimensions?)");
}

TEST(UnknownKeys, RangeModel) {
  EXPECT_EQ(error_of("range_model: {offset_sigma: 0.05}\n"),
            "deploy.yaml: range_model.offset_sigma: unknown key (did you mean offset_sigma_m?)");
}

TEST(UnknownKeys, Tf) {
  EXPECT_EQ(error_of("tf: {max_rate: 5}\n"), "deploy.yaml: tf.max_rate: unknown key (did you mean max_rate_hz?)");
}

TEST(UnknownKeys, Security) {
  EXPECT_EQ(error_of("security: {kyes: keys}\n"), "deploy.yaml: security.kyes: unknown key (did you mean keys?)");
}

}  // namespace
