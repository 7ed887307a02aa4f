// The deployment loader: every kind of mistake gives one line naming the file, the key and the problem.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "load_error.hpp"
#include "uwb/config/deployment.hpp"

namespace {
using uwb::config::ConfigError;
using uwb::config::Deployment;
using uwb::config::parse_deployment;
namespace fs = std::filesystem;

const char* kAnchors = R"(
anchors:
  - id: 1
  - id: 2
  - id: 3
)";

Deployment parse(const std::string& text) { return parse_deployment(text, "site.yaml", "/etc/uwb"); }

// The one-line error for `text`, or "" if it loaded.
std::string error_of(const std::string& text) { return uwb::config::testing::load_error(text, "site.yaml"); }

TEST(Deployment, FullContractExampleLoads) {
  const Deployment d = parse(R"(
domain_id: 7
network: net0
anchors:
  - id: 1
  - id: 2
  - id: 3
  - id: 4
    height: 0.3
    position: [4.0, 3.0, 0.3]
    fixed: true
calibrator:
  dimensions: 2
  measurements_per_pair: 5
  estimate_bias: true
  period_s: 10
  state_file: /var/lib/uwb/anchors.yaml
localizer:
  dimensions: 3
  tag_height: 1.5
devices:
  - port: /dev/ttyACM0
    baud: 115200
    protocol: tiers-autocal
    role: anchor
    id: 1
    range_offset: -0.36
  - port: tty/tag7
    protocol: pans-shell
    role: tag
    id: 0x22E
)");
  EXPECT_EQ(d.domain_id, 7);
  EXPECT_EQ(d.network, "net0");
  ASSERT_EQ(d.anchors.size(), 4u);
  EXPECT_TRUE(d.anchors[3].fixed);
  EXPECT_DOUBLE_EQ(*d.anchors[3].height, 0.3);
  EXPECT_DOUBLE_EQ((*d.anchors[3].position)[0], 4.0);
  EXPECT_FALSE(d.anchors[0].position.has_value());
  EXPECT_EQ(d.calibrator.dimensions, 2);
  EXPECT_EQ(d.calibrator.measurements_per_pair, 5);
  EXPECT_TRUE(d.calibrator.estimate_bias);
  EXPECT_DOUBLE_EQ(d.calibrator.period_s, 10.0);
  EXPECT_EQ(d.calibrator.state_file, "/var/lib/uwb/anchors.yaml");
  EXPECT_EQ(d.localizer.dimensions, 3);
  EXPECT_DOUBLE_EQ(d.localizer.tag_height, 1.5);
  ASSERT_EQ(d.devices.size(), 2u);
  EXPECT_EQ(d.devices[0].protocol, uwb::config::Protocol::TiersAutocal);
  EXPECT_DOUBLE_EQ(d.devices[0].range_offset, -0.36);
  EXPECT_EQ(d.devices[1].protocol, uwb::config::Protocol::PansShell);
  EXPECT_EQ(d.devices[1].role, uwb::config::Role::Tag);
  EXPECT_EQ(d.devices[1].id, 0x22E);
  EXPECT_EQ(d.devices[1].port, "/etc/uwb/tty/tag7") << "relative paths resolve against the file's folder";
  EXPECT_EQ(d.anchor_index(4), 3);
  EXPECT_EQ(d.anchor_index(9), -1);
}

TEST(Deployment, DefaultsWhenSectionsAreAbsent) {
  const Deployment d = parse(kAnchors);
  EXPECT_EQ(d.domain_id, 0);
  EXPECT_EQ(d.network, "net0");
  EXPECT_EQ(d.calibrator.dimensions, 2);
  EXPECT_EQ(d.calibrator.measurements_per_pair, 5);
  EXPECT_EQ(d.localizer.dimensions, 3);
  EXPECT_TRUE(d.devices.empty());
}

TEST(Deployment, RangeModelAndRealRangeDefaults) {
  const Deployment d = parse(kAnchors);
  EXPECT_DOUBLE_EQ(d.range_model.systematic_sigma_m, 0.07);  // fitted: docs/real_ranges.md
  EXPECT_DOUBLE_EQ(d.range_model.offset_sigma_m, 0.06);
  EXPECT_TRUE(d.calibrator.estimate_bias);
  EXPECT_FALSE(d.calibrator.refuse_ambiguous_outliers);
  EXPECT_DOUBLE_EQ(d.localizer.height_prior_sigma_m, 0.0);  // no tag_height given
  const Deployment given = parse(std::string(kAnchors) +
                                 "range_model: {systematic_sigma_m: 0.1, offset_sigma_m: 0}\n"
                                 "calibrator: {refuse_ambiguous_outliers: true}\n"
                                 "localizer: {dimensions: 3, tag_height: 1.2}\n");
  EXPECT_DOUBLE_EQ(given.range_model.systematic_sigma_m, 0.1);
  EXPECT_DOUBLE_EQ(given.range_model.offset_sigma_m, 0.0);
  EXPECT_TRUE(given.calibrator.refuse_ambiguous_outliers);
  EXPECT_DOUBLE_EQ(given.localizer.height_prior_sigma_m, 0.3);  // 3-D with tag_height: a soft prior
  EXPECT_DOUBLE_EQ(parse(std::string(kAnchors) + "localizer: {dimensions: 3, tag_height: 1.2, height_prior_sigma_m: 0}\n")
                       .localizer.height_prior_sigma_m,
                   0.0);
  EXPECT_EQ(error_of(std::string(kAnchors) + "range_model: {systematic_sigma_m: -1}\n"),
            "site.yaml: range_model.systematic_sigma_m: must be in 0..10 metres, got -1");
  EXPECT_EQ(error_of(std::string(kAnchors) + "range_model: 3\n"), "site.yaml: range_model: expected a mapping of keys");
}

TEST(Deployment, MissingFile) {
  try {
    uwb::config::load_deployment("/nonexistent/deploy.yaml");
    FAIL() << "loaded a missing file";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/deploy.yaml: cannot read: no such file");
  }
}

TEST(Deployment, NotYaml) {
  EXPECT_EQ(error_of("anchors: [1, 2\n"), "site.yaml: line 2: not valid YAML: end of sequence flow not found");
}

TEST(Deployment, WrongType) {
  EXPECT_EQ(error_of(std::string(kAnchors) + "domain_id: seven\n"),
            "site.yaml: domain_id: expected an integer, got 'seven'");
  EXPECT_EQ(error_of(std::string(kAnchors) + "calibrator:\n  estimate_bias: maybe\n"),
            "site.yaml: calibrator.estimate_bias: expected true or false, got 'maybe'");
  EXPECT_EQ(error_of("anchors:\n  - id: 1\n  - id: 2\n  - id: 3\n    position: [1, 2]\n"),
            "site.yaml: anchors[2].position: expected a list [x, y, z] in metres");
  EXPECT_EQ(error_of(std::string(kAnchors) + "calibrator: 5\n"),
            "site.yaml: calibrator: expected a mapping of keys");
}

TEST(Deployment, OutOfRange) {
  EXPECT_EQ(error_of(std::string(kAnchors) + "calibrator:\n  dimensions: 4\n"),
            "site.yaml: calibrator.dimensions: must be in 2..3, got 4");
  EXPECT_EQ(error_of(std::string(kAnchors) + "calibrator:\n  period_s: -1\n"),
            "site.yaml: calibrator.period_s: must be >= 0 seconds, got -1 (0 = only on command)");
}

TEST(Deployment, UnknownProtocol) {
  EXPECT_EQ(error_of(std::string(kAnchors) + "devices:\n  - {port: /dev/ttyACM0, protocol: pozyx, id: 1}\n"),
            "site.yaml: devices[0].protocol: unknown protocol 'pozyx' (expected tiers-autocal, "
            "pans-shell or pans-tlv)");
}

TEST(Deployment, UnknownRole) {
  EXPECT_EQ(error_of(std::string(kAnchors) +
                     "devices:\n  - {port: /dev/ttyACM0, protocol: pans-tlv, role: beacon, id: 1}\n"),
            "site.yaml: devices[0].role: unknown role 'beacon' (expected anchor or tag)");
}

TEST(Deployment, DuplicateAnchorIds) {
  EXPECT_EQ(error_of("anchors:\n  - id: 1\n  - id: 2\n  - id: 1\n"),
            "site.yaml: anchors[2].id: duplicate anchor id 1");
}

TEST(Deployment, FewerThanThreeAnchors) {
  EXPECT_EQ(error_of("anchors:\n  - id: 1\n  - id: 2\n"), "site.yaml: anchors: needs at least 3 anchors, got 2");
  EXPECT_EQ(error_of("domain_id: 1\n"), "site.yaml: anchors: missing (list the anchors in calibration order)");
  EXPECT_EQ(error_of(std::string(kAnchors) + "calibrator:\n  dimensions: 3\n"),
            "site.yaml: anchors: calibrator.dimensions 3 needs at least 4 anchors, got 3");
}

TEST(Deployment, FixedAnchorWithoutPosition) {
  EXPECT_EQ(error_of("anchors:\n  - id: 1\n  - id: 2\n  - id: 3\n    fixed: true\n"),
            "site.yaml: anchors[2].position: fixed anchor without a position [x, y, z]");
}

TEST(Deployment, DeviceMistakes) {
  EXPECT_EQ(error_of(std::string(kAnchors) + "devices:\n  - {protocol: pans-tlv, id: 1}\n"),
            "site.yaml: devices[0].port: missing (the serial device path, e.g. /dev/ttyACM0)");
  EXPECT_EQ(error_of(std::string(kAnchors) + "devices:\n  - {port: /dev/a, protocol: pans-tlv, id: 9}\n"),
            "site.yaml: devices[0].id: anchor device id 9 is not in anchors:");
  EXPECT_EQ(error_of(std::string(kAnchors) +
                     "devices:\n  - {port: /dev/a, protocol: pans-tlv, id: 1}\n  - {port: /dev/a, protocol: "
                     "pans-tlv, id: 2}\n"),
            "site.yaml: devices[1].port: duplicate port /dev/a");
  EXPECT_EQ(error_of(std::string(kAnchors) + "devices:\n  - {port: /dev/a, protocol: pans-tlv, id: 1, baud: 12}\n"),
            "site.yaml: devices[0].baud: must be in 1200..4000000, got 12");
}

TEST(Deployment, QosProfilesMustExist) {
  EXPECT_EQ(error_of(std::string(kAnchors) + "qos_profiles: qos/missing.xml\n"),
            "site.yaml: qos_profiles: no such file: /etc/uwb/qos/missing.xml");
}

TEST(Deployment, RosDomainIdOverrides) {
  const Deployment d = parse(std::string(kAnchors) + "domain_id: 3\n");
  ::unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(uwb::config::effective_domain_id(d), 3);
  ::setenv("ROS_DOMAIN_ID", "42", 1);
  EXPECT_EQ(uwb::config::effective_domain_id(d), 42);
  ::setenv("ROS_DOMAIN_ID", "abc", 1);
  EXPECT_THROW(uwb::config::effective_domain_id(d), ConfigError);
  ::unsetenv("ROS_DOMAIN_ID");
}

// $run_dir in any string: UWB_RUN_DIR, else a folder keyed by network and (effective) domain.
TEST(Deployment, RunDirIsExpandedEverywhere) {
  const std::string text = std::string(kAnchors) + "network: site a\ndomain_id: 7\n" +
                           "devices:\n  - {port: $run_dir/anchor1, protocol: tiers-autocal, role: anchor, id: 1}\n" +
                           "sim: {ground_truth: $run_dir/truth.csv, faults: [{port: '$run_dir/anchor1'}]}\n";
  ::unsetenv("ROS_DOMAIN_ID");
  ::unsetenv(uwb::config::kRunDirVariable);
  Deployment d = parse(text);
  EXPECT_EQ(d.run_dir, "/tmp/uwb-site_a-domain7");
  EXPECT_EQ(d.devices.at(0).port, "/tmp/uwb-site_a-domain7/anchor1");
  EXPECT_EQ(d.root["sim"]["ground_truth"].as<std::string>(), "/tmp/uwb-site_a-domain7/truth.csv");
  EXPECT_EQ(d.root["sim"]["faults"][0]["port"].as<std::string>(), "/tmp/uwb-site_a-domain7/anchor1");
  ::setenv("ROS_DOMAIN_ID", "12", 1);
  EXPECT_EQ(parse(text).devices.at(0).port, "/tmp/uwb-site_a-domain12/anchor1");
  ::setenv(uwb::config::kRunDirVariable, "/var/run/uwb/launch_9/", 1);
  d = parse(text);
  EXPECT_EQ(d.run_dir, "/var/run/uwb/launch_9");
  EXPECT_EQ(d.devices.at(0).port, "/var/run/uwb/launch_9/anchor1");
  ::setenv(uwb::config::kRunDirVariable, "relative/dir", 1);
  EXPECT_EQ(error_of(text), "UWB_RUN_DIR: expected an absolute path, got 'relative/dir'");
  ::unsetenv(uwb::config::kRunDirVariable);
  ::unsetenv("ROS_DOMAIN_ID");
}

TEST(Deployment, LoadsFromDiskAndKeepsOtherSections) {
  const fs::path dir = fs::temp_directory_path() / ("uwb_cfg_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream(dir / "d.yaml") << kAnchors << "sim:\n  seed: 11\n";
  }
  const Deployment d = uwb::config::load_deployment(dir / "d.yaml");
  EXPECT_EQ(d.file, dir / "d.yaml");
  EXPECT_EQ(d.root["sim"]["seed"].as<int>(), 11);
  fs::remove_all(dir);
}

}  // namespace

namespace {

const char* kOdometryAnchors = R"(
anchors:
  - {id: 1, odometry_topic: /robot1/odom}
  - {id: 2, odometry_topic: /robot2/odom}
  - id: 3
)";

TEST(Deployment, OdometryTopicsAndOptions) {
  const Deployment d = parse(std::string(kOdometryAnchors) + R"(
calibrator:
  odometry: {trigger_sigma_m: 0.2, scale_sigma: 0.05, floor_sigma_m: 0.001, publish_period_s: 0.2}
localizer:
  use_propagated_map: false
)");
  EXPECT_TRUE(d.uses_odometry());
  EXPECT_EQ(d.anchors[0].odometry_topic, "/robot1/odom");
  EXPECT_EQ(d.anchors[2].odometry_topic, "");
  EXPECT_DOUBLE_EQ(d.calibrator.odometry.trigger_sigma_m, 0.2);
  EXPECT_DOUBLE_EQ(d.calibrator.odometry.scale_sigma, 0.05);
  EXPECT_DOUBLE_EQ(d.calibrator.odometry.floor_sigma_m, 0.001);
  EXPECT_DOUBLE_EQ(d.calibrator.odometry.publish_period_s, 0.2);
  EXPECT_DOUBLE_EQ(d.calibrator.odometry.heading_drift_sigma_rad, 0.01);  // default
  EXPECT_FALSE(d.localizer.use_propagated_map);
  EXPECT_FALSE(parse(kAnchors).uses_odometry());
  EXPECT_TRUE(parse(kAnchors).localizer.use_propagated_map);
}

TEST(Deployment, OdometryMistakes) {
  EXPECT_EQ(error_of("anchors:\n  - {id: 1, odometry_topic: robot1/odom}\n  - id: 2\n  - id: 3\n"),
            "site.yaml: anchors[0].odometry_topic: expected an absolute ROS 2 topic name like /robot1/odom, "
            "got 'robot1/odom'");
  EXPECT_EQ(error_of(std::string(kOdometryAnchors) + "calibrator:\n  odometry: {trigger_sigma_m: 0}\n"),
            "site.yaml: calibrator.odometry.trigger_sigma_m: must be > 0, got 0");
  EXPECT_EQ(error_of(std::string(kOdometryAnchors) + "calibrator:\n  odometry: {scale_sigma: -1}\n"),
            "site.yaml: calibrator.odometry.scale_sigma: must be >= 0, got -1");
  EXPECT_EQ(error_of(std::string(kOdometryAnchors) + "calibrator:\n  odometry: 3\n"),
            "site.yaml: calibrator.odometry: expected a mapping of keys");
  EXPECT_EQ(error_of(std::string(kAnchors) + "calibrator:\n  odometry: {trigger_sigma_m: 0.2}\n"),
            "site.yaml: calibrator.odometry: no anchor names an odometry_topic, so nothing would be propagated");
  EXPECT_EQ(error_of(std::string(kOdometryAnchors) + "  - id: 4\ncalibrator:\n  dimensions: 3\n"),
            "site.yaml: anchors: odometry_topic needs calibrator.dimensions 2 (the odometry propagation is planar)");
  EXPECT_EQ(error_of("anchors:\n  - {id: 1, odometry_topic: /r1/odom}\n  - id: 2\n"
                     "  - {id: 3, position: [0, 5, 0], fixed: true}\n"),
            "site.yaml: anchors[2].fixed: odometry_topic needs the gauge frame: fixed anchors and odometry "
            "propagation do not mix");
  EXPECT_EQ(error_of(std::string(kOdometryAnchors) + "localizer:\n  use_propagated_map: maybe\n"),
            "site.yaml: localizer.use_propagated_map: expected true or false, got 'maybe'");
}

// tf: on by default; anchors and tags apart, or both at once; the rate bounded; typos refused.
TEST(Deployment, TfSection) {
  const Deployment d = parse(kAnchors);
  EXPECT_TRUE(d.tf.anchors);
  EXPECT_TRUE(d.tf.tags);
  EXPECT_DOUBLE_EQ(d.tf.max_rate_hz, 10.0);
  const Deployment given = parse(std::string(kAnchors) + "tf: {anchors: false, max_rate_hz: 2.5}\n");
  EXPECT_FALSE(given.tf.anchors);
  EXPECT_TRUE(given.tf.tags);
  EXPECT_DOUBLE_EQ(given.tf.max_rate_hz, 2.5);
  const Deployment off = parse(std::string(kAnchors) + "tf: false\n");
  EXPECT_FALSE(off.tf.anchors);
  EXPECT_FALSE(off.tf.tags);
  EXPECT_EQ(error_of(std::string(kAnchors) + "tf: {max_rate_hz: 0}\n"), "site.yaml: tf.max_rate_hz: must be > 0 and <= 1000 Hz, got 0");
  EXPECT_EQ(error_of(std::string(kAnchors) + "tf: {max_rate_hz: 5000}\n"),
            "site.yaml: tf.max_rate_hz: must be > 0 and <= 1000 Hz, got 5000");
  EXPECT_EQ(error_of(std::string(kAnchors) + "tf: {max_rate: 5}\n"),
            "site.yaml: tf.max_rate: unknown key (did you mean max_rate_hz?)");
  EXPECT_EQ(error_of(std::string(kAnchors) + "tf: {tags: sometimes}\n"),
            "site.yaml: tf.tags: expected true or false, got 'sometimes'");
  EXPECT_EQ(error_of(std::string(kAnchors) + "tf: maybe\n"), "site.yaml: tf: expected true or false, got 'maybe'");
  EXPECT_EQ(error_of(std::string(kAnchors) + "tf: [1, 2]\n"), "site.yaml: tf: expected a mapping of keys");
}

}  // namespace

// Every deployment file the repository ships loads: checking every key refuses none of them.
// (deploy/security.yaml also needs the keys scripts/make_security.sh writes: only its keys count.)
TEST(DeploymentFiles, TheRepositorysOwnFilesLoad) {
  for (const char* file : {"deploy/demo.yaml", "deploy/compose.deployment.yaml"})
    EXPECT_NO_THROW(uwb::config::load_deployment(std::filesystem::path(UWB_SOURCE_DIR) / file)) << file;
  try {
    uwb::config::load_deployment(std::filesystem::path(UWB_SOURCE_DIR) / "deploy/security.yaml");
  } catch (const uwb::config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("security.keys: no such folder"), std::string::npos) << e.what();
  }
}
