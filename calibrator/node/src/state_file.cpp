#include "uwb/calibrator_node/state_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>
#include <yaml-cpp/yaml.h>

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

std::optional<StoredMap> load_state(const std::string& path) {
  if (!fs::exists(path)) return std::nullopt;
  auto bad = [&](const std::string& what) { return std::runtime_error(path + ": " + what); };
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw bad(std::string("not a readable state file: ") + e.what());
  }
  try {
    StoredMap m;
    if (!root.IsMap() || !root["calibration_id"] || !root["anchors"] || !root["anchors"].IsSequence())
      throw bad("not a state file (needs calibration_id and anchors)");
    m.calibration_id = root["calibration_id"].as<uint32_t>();
    if (root["request_id"]) m.request_id = root["request_id"].as<uint32_t>();
    if (root["residual_rms"]) m.residual_rms = root["residual_rms"].as<double>();
    if (root["stamp"]) m.stamp_s = root["stamp"].as<double>();
    for (const auto& n : root["anchors"]) {
      calibration::AnchorEstimate a;
      a.id = n["id"].as<uint16_t>();
      const auto p = n["position"];
      if (!p.IsSequence() || p.size() != 3) throw bad("anchor " + std::to_string(a.id) + ": position needs 3 values");
      for (int k = 0; k < 3; ++k) a.position[k] = p[k].as<double>();
      if (const auto c = n["covariance"]) {
        if (!c.IsSequence() || c.size() != 9) throw bad("anchor " + std::to_string(a.id) + ": covariance needs 9 values");
        for (int k = 0; k < 9; ++k) a.covariance(k / 3, k % 3) = c[k].as<double>();
      }
      if (n["is_fixed"]) a.is_fixed = n["is_fixed"].as<bool>();
      // (State files written before range offsets were estimated have neither key: 0 = none known.)
      if (n["range_offset"]) a.range_offset = n["range_offset"].as<double>();
      if (n["range_offset_variance"]) a.range_offset_variance = n["range_offset_variance"].as<double>();
      if (!a.position.allFinite() || !a.covariance.allFinite() || !std::isfinite(a.range_offset) ||
          !(a.range_offset_variance >= 0.0) || !std::isfinite(a.range_offset_variance))
        throw bad("anchor " + std::to_string(a.id) + ": non-finite values or a negative range_offset_variance");
      m.anchors.push_back(a);
    }
    if (const auto j = root["joint_covariance"]) {
      const auto n = static_cast<Eigen::Index>(4 * m.anchors.size());
      if (!j.IsSequence() || static_cast<Eigen::Index>(j.size()) != n * n)
        throw bad("joint_covariance needs " + std::to_string(n * n) + " values (4 per anchor, squared)");
      m.joint.resize(n, n);
      for (Eigen::Index k = 0; k < n * n; ++k) m.joint(k / n, k % n) = j[static_cast<std::size_t>(k)].as<double>();
      if (!m.joint.allFinite()) throw bad("joint_covariance has non-finite values");
    }
    return m;
  } catch (const YAML::Exception& e) {
    throw bad(std::string("malformed state file: ") + e.what());
  }
}

}  // namespace uwb::calibrator_node
