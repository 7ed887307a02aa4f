#include "uwb/sim/deployment_writer.hpp"

#include <fstream>
#include <stdexcept>

#include <unistd.h>

#include <yaml-cpp/yaml.h>

namespace uwb::sim {

namespace fs = std::filesystem;

std::string deployment_with_ports(const config::Deployment& d, const std::vector<std::string>& ports) {
  YAML::Node root = YAML::Clone(d.root);
  if (YAML::Node devices = root["devices"]; devices && devices.IsSequence()) {
    for (std::size_t i = 0; i < devices.size() && i < ports.size(); ++i) devices[i]["port"] = ports[i];
  }
  if (!d.qos_profiles.empty()) root["qos_profiles"] = d.qos_profiles;
  if (!d.calibrator.state_file.empty() && root["calibrator"]) {
    root["calibrator"]["state_file"] = d.calibrator.state_file;
  }
  if (YAML::Node sim = root["sim"]; sim && sim.IsMap() && sim["ground_truth"] &&
                                    sim["ground_truth"].IsScalar()) {
    const fs::path gt = sim["ground_truth"].Scalar();
    if (gt.is_relative()) sim["ground_truth"] = (d.file.parent_path() / gt).lexically_normal().string();
  }
  YAML::Emitter out;
  out << root;
  return std::string("# Written by uwb_sim from ") + d.file.string() +
         ": device ports point at the emulator's pseudo-terminals.\n" + out.c_str() + "\n";
}

void write_deployment_with_ports(const config::Deployment& d, const std::vector<std::string>& ports,
                                 const fs::path& out) {
  std::error_code ec;
  if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
  const fs::path tmp = out.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::out | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write " + out.string());
    f << deployment_with_ports(d, ports);
    if (!f.flush()) throw std::runtime_error("cannot write " + out.string());
  }
  fs::rename(tmp, out, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + out.string());
  }
}

}  // namespace uwb::sim
