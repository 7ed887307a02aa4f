#include "uwb/config/deployment.hpp"

#include "uwb/config/yaml_reader.hpp"

#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <set>

namespace uwb::config {
namespace {

namespace fs = std::filesystem;

// Every error line reads "<file>: <key>: <problem>" (uwb/config/yaml_reader.hpp).
using Reader = YamlReader;

const KnownKeys kTopKeys = {"domain_id", "network", "qos_profiles", "participant_profile", "anchors",
                            "calibrator", "localizer", "range_model", "tf", "security", "devices",
                            "sim",      // uwb_sim's (sim/src/scenario.cpp)
                            "launch"};  // uwb_launch's (launch/src/launch_plan.cpp)
const KnownKeys kAnchorKeys = {"id", "height", "position", "fixed", "position_sigma_m", "odometry_topic"};

AnchorConfig read_anchor(const Reader& r, const YAML::Node& n, const std::string& key) {
  r.require_map(n, key, kAnchorKeys);
  AnchorConfig a;
  if (!n["id"]) r.fail(key + ".id", "missing (every anchor needs an id)");
  a.id = static_cast<uint16_t>(r.integer(n["id"], key + ".id", 0, 65535));
  if (n["height"]) a.height = r.number(n["height"], key + ".height");
  if (n["position"]) a.position = r.vec3(n["position"], key + ".position");
  if (n["fixed"]) a.fixed = r.boolean(n["fixed"], key + ".fixed");
  if (a.fixed && !a.position) r.fail(key + ".position", "fixed anchor without a position [x, y, z]");
  if (n["position_sigma_m"]) {
    a.position_sigma_m =
        r.number(n["position_sigma_m"], key + ".position_sigma_m", Bounds::above_up_to(0.0, 100.0, "metres"));
    if (!a.position) r.fail(key + ".position_sigma_m", "is the uncertainty of a position: give position [x, y, z]");
  }
  if (n["odometry_topic"]) {
    a.odometry_topic = r.string(n["odometry_topic"], key + ".odometry_topic");
    if (a.odometry_topic.size() < 2 || a.odometry_topic[0] != '/')
      r.fail(key + ".odometry_topic", "expected an absolute ROS 2 topic name like /robot1/odom, got '" +
                                          a.odometry_topic + "'");
  }
  return a;
}

Protocol read_protocol(const Reader& r, const YAML::Node& n, const std::string& key) {
  const std::string s = r.string(n, key);
  if (s == "tiers-autocal") return Protocol::TiersAutocal;
  if (s == "pans-shell") return Protocol::PansShell;
  if (s == "pans-tlv") return Protocol::PansTlv;
  r.fail(key, "unknown protocol '" + s + "' (expected tiers-autocal, pans-shell or pans-tlv)");
}

Role read_role(const Reader& r, const YAML::Node& n, const std::string& key) {
  const std::string s = r.string(n, key);
  if (s == "anchor") return Role::Anchor;
  if (s == "tag") return Role::Tag;
  r.fail(key, "unknown role '" + s + "' (expected anchor or tag)");
}

const KnownKeys kDeviceKeys = {"port", "baud", "protocol", "role", "id", "range_scale", "range_offset"};

DeviceConfig read_device(const Reader& r, const YAML::Node& n, const std::string& key) {
  r.require_map(n, key, kDeviceKeys);
  DeviceConfig d;
  if (!n["port"]) r.fail(key + ".port", "missing (the serial device path, e.g. /dev/ttyACM0)");
  d.port = r.path(n["port"], key + ".port");
  if (n["baud"]) d.baud = static_cast<int>(r.integer(n["baud"], key + ".baud", 1200, 4000000));
  if (!n["protocol"]) r.fail(key + ".protocol", "missing (tiers-autocal, pans-shell or pans-tlv)");
  d.protocol = read_protocol(r, n["protocol"], key + ".protocol");
  if (n["role"]) d.role = read_role(r, n["role"], key + ".role");
  if (!n["id"]) r.fail(key + ".id", "missing (anchor id, or the tag's short address)");
  d.id = static_cast<uint16_t>(r.integer(n["id"], key + ".id", 0, 65535));
  if (n["range_scale"]) d.range_scale = r.number(n["range_scale"], key + ".range_scale", Bounds::positive());
  if (n["range_offset"]) d.range_offset = r.number(n["range_offset"], key + ".range_offset");
  return d;
}

const KnownKeys kOdometryKeys = {"trigger_sigma_m", "scale_sigma", "heading_drift_sigma_rad",
                                 "floor_sigma_m", "publish_period_s", "min_interval_s"};

OdometryConfig read_odometry(const Reader& r, const YAML::Node& n) {
  OdometryConfig o;
  r.require_map(n, "calibrator.odometry", kOdometryKeys);
  const auto positive = [&](const char* name, double& field, bool zero_ok) {
    if (!n[name]) return;
    const std::string key = std::string("calibrator.odometry.") + name;
    field = r.number(n[name], key, zero_ok ? Bounds::at_least(0.0) : Bounds::positive());
  };
  positive("trigger_sigma_m", o.trigger_sigma_m, false);
  positive("scale_sigma", o.scale_sigma, true);
  positive("heading_drift_sigma_rad", o.heading_drift_sigma_rad, true);
  positive("floor_sigma_m", o.floor_sigma_m, true);
  positive("publish_period_s", o.publish_period_s, false);
  positive("min_interval_s", o.min_interval_s, true);
  return o;
}

const KnownKeys kCalibratorKeys = {"dimensions", "measurements_per_pair", "estimate_bias",
                                   "refuse_ambiguous_outliers", "period_s", "refine_period_s", "state_file",
                                   "method", "round_timeout_s", "odometry"};

CalibratorConfig read_calibrator(const Reader& r, const YAML::Node& n) {
  CalibratorConfig c;
  if (!n) return c;
  r.require_map(n, "calibrator", kCalibratorKeys);
  if (n["dimensions"]) c.dimensions = static_cast<int>(r.integer(n["dimensions"], "calibrator.dimensions", 2, 3));
  if (n["measurements_per_pair"])
    c.measurements_per_pair = static_cast<uint16_t>(
        r.integer(n["measurements_per_pair"], "calibrator.measurements_per_pair", 1, 1000));
  if (n["estimate_bias"]) c.estimate_bias = r.boolean(n["estimate_bias"], "calibrator.estimate_bias");
  if (n["refuse_ambiguous_outliers"])
    c.refuse_ambiguous_outliers = r.boolean(n["refuse_ambiguous_outliers"], "calibrator.refuse_ambiguous_outliers");
  if (n["period_s"])
    c.period_s = r.number(n["period_s"], "calibrator.period_s",
                          Bounds::at_least(0.0, "seconds").with_note("0 = only on command"));
  if (n["refine_period_s"])
    c.refine_period_s = r.number(n["refine_period_s"], "calibrator.refine_period_s",
                                 Bounds::at_least(0.0, "seconds").with_note("0 = never refined from tags"));
  if (n["state_file"]) c.state_file = r.path(n["state_file"], "calibrator.state_file");
  if (n["method"]) {
    const std::string m = r.string(n["method"], "calibrator.method");
    if (m == "robust") c.method = CalibrationMethod::Robust;
    else if (m == "paper") c.method = CalibrationMethod::Paper;
    else r.fail("calibrator.method", "unknown method '" + m + "' (expected robust or paper)");
  }
  if (n["round_timeout_s"])
    c.round_timeout_s = r.number(n["round_timeout_s"], "calibrator.round_timeout_s", Bounds::positive("seconds"));
  if (n["odometry"]) c.odometry = read_odometry(r, n["odometry"]);
  return c;
}

const KnownKeys kRangeModelKeys = {"systematic_sigma_m", "offset_sigma_m"};

RangeModelConfig read_range_model(const Reader& r, const YAML::Node& n) {
  RangeModelConfig m;
  if (!n) return m;
  r.require_map(n, "range_model", kRangeModelKeys);
  auto non_negative = [&](const char* name, double& field) {
    if (!n[name]) return;
    const std::string key = std::string("range_model.") + name;
    field = r.number(n[name], key, Bounds::in(0.0, 10.0, "metres"));
  };
  non_negative("systematic_sigma_m", m.systematic_sigma_m);
  non_negative("offset_sigma_m", m.offset_sigma_m);
  return m;
}

const KnownKeys kLocalizerKeys = {"dimensions", "tag_height", "height_prior_sigma_m", "use_propagated_map", "shards"};

LocalizerConfig read_localizer(const Reader& r, const YAML::Node& n) {
  LocalizerConfig l;
  if (!n) return l;
  r.require_map(n, "localizer", kLocalizerKeys);
  if (n["dimensions"]) l.dimensions = static_cast<int>(r.integer(n["dimensions"], "localizer.dimensions", 2, 3));
  if (n["tag_height"]) l.tag_height = r.number(n["tag_height"], "localizer.tag_height");
  if (n["tag_height"] && l.dimensions == 3) l.height_prior_sigma_m = 0.3;
  if (n["height_prior_sigma_m"])
    l.height_prior_sigma_m = r.number(n["height_prior_sigma_m"], "localizer.height_prior_sigma_m",
                                      Bounds::at_least(0.0, "metres").with_note("0 = no prior"));
  if (n["use_propagated_map"])
    l.use_propagated_map = r.boolean(n["use_propagated_map"], "localizer.use_propagated_map");
  if (n["shards"]) l.shards = static_cast<int>(r.integer(n["shards"], "localizer.shards", 1, 64));
  return l;
}

const KnownKeys kTfKeys = {"anchors", "tags", "max_rate_hz"};

// tf: {anchors, tags, max_rate_hz}, or tf: false / true for both.
TfConfig read_tf(const Reader& r, const YAML::Node& n) {
  TfConfig t;
  if (!n) return t;
  if (n.IsScalar()) {
    t.anchors = t.tags = r.boolean(n, "tf");
    return t;
  }
  r.require_map(n, "tf", kTfKeys);
  if (n["anchors"]) t.anchors = r.boolean(n["anchors"], "tf.anchors");
  if (n["tags"]) t.tags = r.boolean(n["tags"], "tf.tags");
  if (n["max_rate_hz"])
    t.max_rate_hz = r.number(n["max_rate_hz"], "tf.max_rate_hz", Bounds::above_up_to(0.0, 1000.0, "Hz"));
  return t;
}

}  // namespace

bool Deployment::uses_odometry() const {
  for (const auto& a : anchors)
    if (!a.odometry_topic.empty()) return true;
  return false;
}

int Deployment::anchor_index(uint16_t id) const {
  for (size_t i = 0; i < anchors.size(); ++i)
    if (anchors[i].id == id) return static_cast<int>(i);
  return -1;
}

namespace {

// Replaces $run_dir in every value of the document, sections other tools own (sim:, launch:) included.
void expand_run_dir(YAML::Node node, const std::string& run_dir) {
  static const std::string kToken = "$run_dir";
  if (node.IsScalar()) {
    std::string s = node.Scalar();
    bool changed = false;
    for (size_t at = s.find(kToken); at != std::string::npos; at = s.find(kToken, at + run_dir.size())) {
      s.replace(at, kToken.size(), run_dir);
      changed = true;
    }
    if (changed) node = s;
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) expand_run_dir(node[i], run_dir);
  } else if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) expand_run_dir(it->second, run_dir);
  }
}

Deployment read_deployment(const Reader& r, YAML::Node document) {
  Deployment d;
  d.root = std::move(document);
  if (!d.root.IsMap()) r.fail("(top level)", "expected a mapping with anchors:, calibrator:, ...");
  r.check_keys(d.root, "", kTopKeys);
  const YAML::Node& root = d.root;

  if (root["domain_id"]) d.domain_id = static_cast<int>(r.integer(root["domain_id"], "domain_id", 0, 232));
  if (root["network"]) {
    d.network = r.string(root["network"], "network");
    if (d.network.empty()) r.fail("network", "must not be empty (it is the header.frame_id)");
  }
  d.run_dir = run_dir(d.network, effective_domain_id(d));
  expand_run_dir(d.root, d.run_dir);
  if (root["qos_profiles"]) {
    d.qos_profiles = r.path(root["qos_profiles"], "qos_profiles");
    if (!fs::exists(d.qos_profiles)) r.fail("qos_profiles", "no such file: " + d.qos_profiles);
  }

  if (root["participant_profile"])
    d.participant_profile = r.string(root["participant_profile"], "participant_profile");

  const YAML::Node anchors = root["anchors"];
  if (!anchors) r.fail("anchors", "missing (list the anchors in calibration order)");
  if (!anchors.IsSequence()) r.fail("anchors", "expected a list of anchors");
  std::set<uint16_t> ids;
  for (size_t i = 0; i < anchors.size(); ++i) {
    const std::string key = "anchors[" + std::to_string(i) + "]";
    AnchorConfig a = read_anchor(r, anchors[i], key);
    if (!ids.insert(a.id).second) r.fail(key + ".id", "duplicate anchor id " + std::to_string(a.id));
    d.anchors.push_back(a);
  }
  if (d.anchors.size() < 3)
    r.fail("anchors", "needs at least 3 anchors, got " + std::to_string(d.anchors.size()));

  d.calibrator = read_calibrator(r, root["calibrator"]);
  d.localizer = read_localizer(r, root["localizer"]);
  d.range_model = read_range_model(r, root["range_model"]);
  d.tf = read_tf(r, root["tf"]);
  d.security = read_security(root["security"], r.file(), r.base_dir());
  if (d.calibrator.dimensions == 3 && d.anchors.size() < 4)
    r.fail("anchors", "calibrator.dimensions 3 needs at least 4 anchors, got " + std::to_string(d.anchors.size()));
  if (d.uses_odometry()) {
    // The propagation is planar and works in the paper's gauge (anchor 0 origin, anchor 1 on +x).
    if (d.calibrator.dimensions != 2)
      r.fail("anchors", "odometry_topic needs calibrator.dimensions 2 (the odometry propagation is planar)");
    for (size_t i = 0; i < d.anchors.size(); ++i)
      if (d.anchors[i].fixed)
        r.fail("anchors[" + std::to_string(i) + "].fixed",
               "odometry_topic needs the gauge frame: fixed anchors and odometry propagation do not mix");
  } else if (root["calibrator"] && root["calibrator"]["odometry"]) {
    r.fail("calibrator.odometry", "no anchor names an odometry_topic, so nothing would be propagated");
  }

  if (const YAML::Node devices = root["devices"]) {
    if (!devices.IsSequence()) r.fail("devices", "expected a list of serial devices");
    std::set<std::string> ports;
    for (size_t i = 0; i < devices.size(); ++i) {
      const std::string key = "devices[" + std::to_string(i) + "]";
      DeviceConfig dev = read_device(r, devices[i], key);
      if (!ports.insert(dev.port).second) r.fail(key + ".port", "duplicate port " + dev.port);
      if (dev.role == Role::Anchor && !ids.count(dev.id))
        r.fail(key + ".id", "anchor device id " + std::to_string(dev.id) + " is not in anchors:");
      d.devices.push_back(dev);
    }
  }
  return d;
}

}  // namespace

Deployment parse_deployment(const std::string& yaml_text, const std::string& name,
                            const fs::path& base_dir) {
  const Reader r(name, base_dir);
  return read_deployment(r, r.parse(yaml_text));
}

Deployment load_deployment(const fs::path& file) {
  std::error_code ec;
  const fs::path abs = fs::absolute(file, ec).lexically_normal();
  const Reader r(file.string(), abs.parent_path());
  Deployment d = read_deployment(r, r.load());
  d.file = abs;
  return d;
}

int effective_domain_id(const Deployment& d) {
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return d.domain_id;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(env, &end, 10);
  if (errno != 0 || *end != '\0' || v < 0 || v > 232)
    throw ConfigError(std::string("ROS_DOMAIN_ID: expected an integer 0..232, got '") + env + "'");
  return static_cast<int>(v);
}

std::string run_dir(const std::string& network, int effective_domain) {
  const char* env = std::getenv(kRunDirVariable);
  if (env != nullptr && *env != '\0') {
    if (env[0] != '/') throw ConfigError(std::string(kRunDirVariable) + ": expected an absolute path, got '" + env + "'");
    std::string dir = fs::path(env).lexically_normal().string();
    if (dir.size() > 1 && dir.back() == '/') dir.pop_back();
    return dir;
  }
  std::string safe = network;
  for (char& c : safe)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return "/tmp/uwb-" + safe + "-domain" + std::to_string(effective_domain);
}

}  // namespace uwb::config
