#include "uwb/calibrator_node/state_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include "uwb/config/deployment.hpp"
#include "uwb/config/yaml_reader.hpp"

namespace uwb::calibrator_node {
namespace fs = std::filesystem;

void save_state(const std::string& path, const StoredMap& map) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment("uwb_calibrator state: the last anchor map, restored on start");
  out << YAML::BeginMap;
  out << YAML::Key << "calibration_id" << YAML::Value << map.calibration_id;
  out << YAML::Key << "request_id" << YAML::Value << map.request_id;
  out << YAML::Key << "residual_rms" << YAML::Value << map.residual_rms;
  out << YAML::Key << "stamp" << YAML::Value << map.stamp_s;
  out << YAML::Key << "anchors" << YAML::Value << YAML::BeginSeq;
  for (const auto& a : map.anchors) {
    out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << a.id;
    out << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginSeq << a.position.x()
        << a.position.y() << a.position.z() << YAML::EndSeq;
    out << YAML::Key << "covariance" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out << a.covariance(r, c);
    out << YAML::EndSeq;
    out << YAML::Key << "is_fixed" << YAML::Value << a.is_fixed;
    out << YAML::Key << "range_offset" << YAML::Value << a.range_offset;
    out << YAML::Key << "range_offset_variance" << YAML::Value << a.range_offset_variance << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (map.joint.size() > 0) {
    out << YAML::Key << "joint_covariance" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (Eigen::Index r = 0; r < map.joint.rows(); ++r)
      for (Eigen::Index c = 0; c < map.joint.cols(); ++c) out << map.joint(r, c);
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;

  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) throw std::runtime_error(path + ": cannot write the state file");
    f << out.c_str() << "\n";
    f.flush();
    if (!f) throw std::runtime_error(path + ": writing the state file failed");
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp);
    throw std::runtime_error(path + ": cannot replace the state file: " + ec.message());
  }
}

namespace {

// "<path>: <problem>" without the reader's own "<path>: " in front of the problem.
std::string problem_of(const std::string& path, const std::exception& e) {
  const std::string what = e.what();
  return what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what;
}

const config::KnownKeys kStateKeys = {"calibration_id", "request_id", "residual_rms", "stamp", "anchors",
                                      "joint_covariance"};
const config::KnownKeys kAnchorKeys = {"id", "position", "covariance", "is_fixed", "range_offset",
                                       "range_offset_variance"};

calibration::AnchorEstimate read_anchor(const config::YamlReader& r, const YAML::Node& n, const std::string& key) {
  r.require_map(n, key, kAnchorKeys);
  calibration::AnchorEstimate a;
  a.id = static_cast<uint16_t>(r.integer(n["id"], key + ".id", 0, 65535));
  const std::string name = "anchor " + std::to_string(a.id);
  // The reader refuses NaN and inf; the message names the anchor, as a user looks it up.
  const auto values = [&](const YAML::Node& v, std::size_t count, const char* what) {
    if (!v.IsSequence() || v.size() != count) r.fail(key, name + ": " + what + " needs " + std::to_string(count) + " values");
    std::vector<double> out;
    for (const YAML::Node& x : v) {
      try {
        out.push_back(r.number(x, key + "." + what));
      } catch (const config::ConfigError& e) {
        r.fail(key, name + ": non-finite values (" + problem_of(r.file(), e) + ")");
      }
    }
    return out;
  };
  const std::vector<double> p = values(n["position"], 3, "position");
  a.position = Eigen::Vector3d(p[0], p[1], p[2]);
  if (n["covariance"]) {
    const std::vector<double> c = values(n["covariance"], 9, "covariance");
    for (int k = 0; k < 9; ++k) a.covariance(k / 3, k % 3) = c[static_cast<std::size_t>(k)];
  }
  if (n["is_fixed"]) a.is_fixed = r.boolean(n["is_fixed"], key + ".is_fixed");
  // (State files written before range offsets were estimated have neither key: 0 = none known.)
  if (n["range_offset"]) a.range_offset = r.number(n["range_offset"], key + ".range_offset");
  if (n["range_offset_variance"])
    a.range_offset_variance = r.number(n["range_offset_variance"], key + ".range_offset_variance",
                                       config::Bounds::at_least(0.0, "m^2"));
  return a;
}

Eigen::MatrixXd read_joint(const config::YamlReader& r, const YAML::Node& j, std::size_t anchors) {
  const auto n = static_cast<Eigen::Index>(4 * anchors);
  const std::vector<double> v = r.numbers(j, "joint_covariance");
  if (static_cast<Eigen::Index>(v.size()) != n * n)
    r.fail("joint_covariance", "needs " + std::to_string(n * n) + " values (4 per anchor, squared), got " +
                                   std::to_string(v.size()));
  Eigen::MatrixXd joint(n, n);
  for (Eigen::Index k = 0; k < n * n; ++k) joint(k / n, k % n) = v[static_cast<std::size_t>(k)];
  return joint;
}

}  // namespace

std::optional<StoredMap> load_state(const std::string& path) {
  if (!fs::exists(path)) return std::nullopt;
  const config::YamlReader r(path);
  YAML::Node root;
  try {
    root = r.load();
  } catch (const config::ConfigError& e) {
    throw std::runtime_error(path + ": not a readable state file (" + problem_of(path, e) + ")");
  }
  if (!root.IsMap() || !root["calibration_id"] || !root["anchors"] || !root["anchors"].IsSequence())
    throw std::runtime_error(path + ": not a state file (needs calibration_id and anchors)");
  try {
    r.check_keys(root, "", kStateKeys);
    StoredMap m;
    m.calibration_id = static_cast<uint32_t>(r.integer(root["calibration_id"], "calibration_id", 0, 4294967295L));
    if (root["request_id"]) m.request_id = static_cast<uint32_t>(r.integer(root["request_id"], "request_id", 0, 4294967295L));
    if (root["residual_rms"]) m.residual_rms = r.number(root["residual_rms"], "residual_rms");
    if (root["stamp"]) m.stamp_s = r.number(root["stamp"], "stamp");
    for (std::size_t i = 0; i < root["anchors"].size(); ++i)
      m.anchors.push_back(read_anchor(r, root["anchors"][i], "anchors[" + std::to_string(i) + "]"));
    if (const YAML::Node j = root["joint_covariance"]) m.joint = read_joint(r, j, m.anchors.size());
    return m;
  } catch (const config::ConfigError& e) {
    throw std::runtime_error(path + ": malformed state file: " + problem_of(path, e));
  }
}

}  // namespace uwb::calibrator_node
