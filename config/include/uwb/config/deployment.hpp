// The deployment file (docs/interfaces.md, The deployment file): one YAML file describes a
// deployment, and every participant reads the parts it needs. load_deployment() validates it and
// throws ConfigError with one line naming the file, the key and the problem.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "uwb/config/device_kind.hpp"
#include "uwb/config/security.hpp"

namespace uwb::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct AnchorConfig {
  uint16_t id = 0;
  std::optional<double> height;             // known mounting height, metres
  std::optional<Eigen::Vector3d> position;  // known position, metres
  bool fixed = false;                       // the position pins the map frame
  // A position without fixed: true is a survey (tape, drawing): a prior of this SD per axis,
  // refined by rounds and by the tags' traffic. Ignored for fixed anchors.
  double position_sigma_m = 0.3;
  std::string odometry_topic;               // ROS 2 topic of the carrying robot's nav_msgs/Odometry
                                            // (e.g. /robot1/odom); empty = none
};

// A device's protocol and role (uwb/config/device_kind.hpp, header-only; the bridge uses them).
using Role = DeviceRole;

struct DeviceConfig {
  std::string port;
  int baud = 115200;
  Protocol protocol = Protocol::TiersAutocal;
  Role role = Role::Anchor;
  uint16_t id = 0;            // anchor id, or the tag's 16-bit short address
  double range_scale = 1.0;   // corrected = raw * range_scale + range_offset
  double range_offset = 0.0;  // metres (the TIERS firmware wants about -0.36)
};

enum class CalibrationMethod { Robust, Paper };

// calibrator.odometry: between calibrations, anchors whose anchors[].odometry_topic is set are
// propagated with their robots' odometry (uwb::propagation), the propagated map is published on
// /uwb/anchors/propagated, and a round is requested when the propagated uncertainty passes
// trigger_sigma_m (besides period_s). Used when any anchor names an odometry_topic.
struct OdometryConfig {
  double trigger_sigma_m = 0.15;          // recalibrate when an anchor's largest 1-sigma axis passes this
  double scale_sigma = 0.02;              // 1-sigma relative error of odometry distances
  double heading_drift_sigma_rad = 0.01;  // drift of the robots' shared heading per calibration interval
  double floor_sigma_m = 0.002;           // per-increment 1-sigma floor (drivers that publish zero covariance)
  double publish_period_s = 0.1;          // propagated map at most this often
  double min_interval_s = 1.0;            // no uncertainty-triggered round sooner than this after the last
};

// range_model: how real ranges err, shared by the calibrator and the localizer. The defaults are
// fitted to real DWM1001/DW1000 ranges with motion-capture truth (docs/real_ranges.md): a range is
// |p_i - p_j| + o_i + o_j + e, o the devices' range offsets (antenna delays, after the bridge's
// devices[].range_offset correction), e a per-pair error that averaging samples does not remove.
struct RangeModelConfig {
  double systematic_sigma_m = 0.07;  // SD of e: sigma^2 = sample_sd^2 / n + systematic_sigma_m^2
  double offset_sigma_m = 0.06;      // SD of the devices' offsets about their common value
};

struct CalibratorConfig {
  int dimensions = 2;
  uint16_t measurements_per_pair = 5;
  bool estimate_bias = true;     // solve the devices' range offsets (their common value and each
                                 // device's share, range_model.offset_sigma_m) with the positions
  bool refuse_ambiguous_outliers = false;  // true: refuse a round whose NLOS ranges cannot be
                                           // located; false: publish the best map, the suspect
                                           // anchors' covariance grown, and say so in DONE
  double period_s = 10.0;        // 0 = only on command
  double refine_period_s = 5.0;  // at most this often, a map refined from the tags' streamed
                                 // ranges; 0 = never refined from tags
  std::string state_file;        // empty = none; resolved against the deployment file's folder
  CalibrationMethod method = CalibrationMethod::Robust;
  double round_timeout_s = 10.0; // START without a round within this: FAILED "no ranges within N s"
  OdometryConfig odometry;
};

struct LocalizerConfig {
  int dimensions = 3;
  double tag_height = 0.0;
  // 3-D: a prior N(tag_height, height_prior_sigma_m^2) on a tag's height, for anchors (nearly) in
  // one plane, where ranges barely see the height and trade it for the tag's range offset. By
  // default 0.3 m when tag_height is given in 3-D, else none (0); the key overrides.
  double height_prior_sigma_m = 0.0;
  bool use_propagated_map = true;  // also take /uwb/anchors/propagated (odometry between calibrations)
  // Localizer processes sharing the tags (1..64); each is started with --shard K (0..shards-1).
  int shards = 1;
};

// tf: the anchors' and tags' frames on /tf (tf2_msgs/msg/TFMessage), below the map frame `network`.
struct TfConfig {
  bool anchors = true;        // the calibrator sends <network> -> <network>/anchor_<id>
  bool tags = true;           // the localizer sends <network> -> <network>/tag_<hex4>
  double max_rate_hz = 10.0;  // anchors: the current map's frames this often; tags: each tag's at
                              // most this often. > 0
};

struct Deployment {
  std::filesystem::path file;    // where it was loaded from (absolute)
  int domain_id = 0;             // as written in the file; see effective_domain_id()
  std::string network = "net0";  // header.frame_id of everything published
  std::string qos_profiles;      // absolute path, or empty: the project's own profiles
  std::string participant_profile;  // XML participant profile name (e.g. udp_only); empty = default
  std::vector<AnchorConfig> anchors;
  CalibratorConfig calibrator;
  LocalizerConfig localizer;
  RangeModelConfig range_model;
  TfConfig tf;
  std::vector<DeviceConfig> devices;
  std::optional<SecurityConfig> security;  // security: (DDS Security); nullopt = off
  std::string run_dir;           // what $run_dir stood for in the file's strings (see run_dir())
  YAML::Node root;               // the whole document, for sections other tools own (e.g. sim:)

  // Index of an anchor id in `anchors`, or -1.
  int anchor_index(uint16_t id) const;
  // Some anchor names an odometry_topic: the calibrator propagates the map between calibrations.
  bool uses_odometry() const;
};

// Loads and validates; throws ConfigError("<file>: <key>: <problem>").
Deployment load_deployment(const std::filesystem::path& file);
// Parses YAML text; `name` stands for the file in error lines. Relative paths resolve against `base_dir`.
Deployment parse_deployment(const std::string& yaml_text, const std::string& name,
                            const std::filesystem::path& base_dir);

// ROS_DOMAIN_ID in the environment overrides the file's domain_id (docs/interfaces.md, Environment).
// Throws ConfigError when the variable is set but not an integer in 0..232.
int effective_domain_id(const Deployment& d);

// The run folder a deployment file names as $run_dir in any string (device ports, sim.ground_truth,
// sim.faults[].port, ...): UWB_RUN_DIR from the environment (uwb_launch sets a folder of its own per
// launch for its children), else /tmp/uwb-<network>-domain<effective domain id>, so two deployments
// on two domains never share emulated device paths. Throws ConfigError as effective_domain_id().
std::string run_dir(const std::string& network, int effective_domain);
inline constexpr const char* kRunDirVariable = "UWB_RUN_DIR";

}  // namespace uwb::config
