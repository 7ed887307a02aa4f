#include "uwb/launch/launch_plan.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "uwb/config/yaml_reader.hpp"

namespace uwb::launch {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;

const config::KnownKeys kProcessKeys = {"name", "executable", "args", "restart", "max_restarts",
                                       "ends_launch", "wait_for_ports", "pass_config", "max_backoff_s"};
const config::KnownKeys kLaunchKeys = {"processes", "grace_s", "port_timeout_s", "start_spacing_s"};

using config::Bounds;
// Every error line reads "<file>: launch.<key>: <problem>" (uwb/config/yaml_reader.hpp).
using SectionReader = config::YamlReader;

// Supervision times (grace, port timeout, backoff): at most an hour.
const Bounds kSeconds = Bounds::in(0.0, 3600.0, "seconds");

RestartPolicy parse_policy(const SectionReader& r, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) r.fail(key, "expected never, on-failure or always");
  const std::string s = r.string(n, key);
  if (s == "never") return RestartPolicy::Never;
  if (s == "on-failure") return RestartPolicy::OnFailure;
  if (s == "always") return RestartPolicy::Always;
  r.fail(key, "expected never, on-failure or always, got '" + s + "'");
}

ProcessSpec node_process(const std::string& name, const std::string& exe, const config::Deployment& d,
                         const std::string& bin_dir, std::vector<std::string> extra) {
  ProcessSpec p;
  p.name = name;
  p.executable = resolve_executable(exe, bin_dir);
  if (p.executable.empty())
    throw ConfigError(d.file.string() + ": launch: executable " + exe + " not found in " + bin_dir +
                      " nor on PATH (build it, or list the processes in a launch: section)");
  p.args = {"--config", d.file.string()};
  p.args.insert(p.args.end(), extra.begin(), extra.end());
  return p;
}

std::vector<ProcessSpec> default_processes(const config::Deployment& d, const std::string& bin_dir) {
  std::vector<ProcessSpec> out;
  const bool sim = d.root && d.root["sim"];
  if (sim) {
    ProcessSpec p = node_process("uwb_sim", "uwb_sim", d, bin_dir, {});
    p.restart = RestartPolicy::Never;
    p.ends_launch = true;
    out.push_back(p);
  }
  // One bridge per emulated robot (anchor device); the tag devices share one more.
  std::vector<std::string> tag_ports;
  for (const auto& dev : d.devices) {
    if (dev.role == config::Role::Tag) {
      tag_ports.push_back(dev.port);
      continue;
    }
    ProcessSpec p = node_process("uwb_bridge_anchor" + std::to_string(dev.id), "uwb_bridge", d, bin_dir,
                                 {"--device", dev.port});
    p.wait_for_ports = sim;
    out.push_back(p);
  }
  if (!tag_ports.empty()) {
    std::vector<std::string> args;
    for (const auto& port : tag_ports) {
      args.push_back("--device");
      args.push_back(port);
    }
    ProcessSpec p = node_process("uwb_bridge_tags", "uwb_bridge", d, bin_dir, args);
    p.wait_for_ports = sim;
    out.push_back(p);
  }
  ProcessSpec calibrator = node_process("uwb_calibrator", "uwb_calibrator", d, bin_dir, {});
  calibrator.wait_for_ports = sim;
  out.push_back(calibrator);
  // localizer.shards: N processes, each serving its share of the tags.
  const int shards = d.localizer.shards;
  for (int k = 0; k < shards; ++k) {
    ProcessSpec p = shards == 1 ? node_process("uwb_localizer", "uwb_localizer", d, bin_dir, {})
                                : node_process("uwb_localizer_shard" + std::to_string(k), "uwb_localizer", d,
                                               bin_dir, {"--shard", std::to_string(k)});
    p.wait_for_ports = sim;
    out.push_back(p);
  }
  return out;
}

std::vector<ProcessSpec> listed_processes(const SectionReader& r, const YAML::Node& list,
                                          const config::Deployment& d, const std::string& bin_dir) {
  if (!list.IsSequence() || list.size() == 0)
    r.fail("launch.processes", "expected a non-empty list of {name, executable, args, restart, ...}");
  std::vector<ProcessSpec> out;
  std::set<std::string> names;
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    const std::string key = "launch.processes[" + std::to_string(i) + "]";
    if (!n.IsMap()) r.fail(key, "expected a mapping {name, executable, args, restart, ...}");
    r.check_keys(n, key, kProcessKeys);
    if (!n["executable"]) r.fail(key + ".executable", "missing");
    ProcessSpec p;
    if (!n["executable"].IsScalar()) r.fail(key + ".executable", "expected a program name or path");
    const std::string exe = r.string(n["executable"], key + ".executable");
    p.executable = resolve_executable(exe, bin_dir);
    if (p.executable.empty()) r.fail(key + ".executable", "'" + exe + "' not found in " + bin_dir + " nor on PATH");
    p.name = n["name"] ? r.string(n["name"], key + ".name") : fs::path(exe).filename().string();
    if (p.name.empty() || p.name.find('/') != std::string::npos) r.fail(key + ".name", "expected a non-empty name without '/'");
    if (!names.insert(p.name).second) r.fail(key + ".name", "'" + p.name + "' is used twice (names must be unique)");
    const bool pass_config = n["pass_config"] ? r.boolean(n["pass_config"], key + ".pass_config") : true;
    if (pass_config) p.args = {"--config", d.file.string()};
    if (const YAML::Node args = n["args"]) {
      if (!args.IsSequence()) r.fail(key + ".args", "expected a list of strings");
      for (size_t j = 0; j < args.size(); ++j)
        p.args.push_back(r.string(args[j], key + ".args[" + std::to_string(j) + "]"));
    }
    if (n["restart"]) p.restart = parse_policy(r, n["restart"], key + ".restart");
    if (n["max_restarts"]) {
      p.max_restarts = static_cast<int>(r.integer(n["max_restarts"], key + ".max_restarts", 0, 1000000));
    }
    if (n["ends_launch"]) p.ends_launch = r.boolean(n["ends_launch"], key + ".ends_launch");
    if (n["wait_for_ports"])
      p.wait_for_ports = r.boolean(n["wait_for_ports"], key + ".wait_for_ports");
    if (n["max_backoff_s"]) {
      p.max_backoff = r.seconds(n["max_backoff_s"], key + ".max_backoff_s", Bounds::in(0.1, 3600.0, "seconds"));
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

const char* to_string(RestartPolicy p) {
  switch (p) {
    case RestartPolicy::Never: return "never";
    case RestartPolicy::OnFailure: return "on-failure";
    case RestartPolicy::Always: return "always";
  }
  return "?";
}

std::string resolve_executable(const std::string& name, const std::string& bin_dir) {
  auto usable = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
  };
  if (name.empty()) return {};
  if (name.find('/') != std::string::npos) return usable(name) ? fs::absolute(name).lexically_normal().string() : "";
  if (usable(fs::path(bin_dir) / name)) return (fs::path(bin_dir) / name).string();
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  std::string dir;
  while (std::getline(ss, dir, ':'))
    if (!dir.empty() && usable(fs::path(dir) / name)) return (fs::path(dir) / name).string();
  return {};
}

LaunchPlan make_launch_plan(const config::Deployment& d, const std::string& bin_dir) {
  const SectionReader r(d.file.string());
  LaunchPlan plan;
  plan.domain_id = config::effective_domain_id(d);
  for (const auto& dev : d.devices) plan.ports.push_back(dev.port);
  if (d.security) plan.start_spacing = std::chrono::milliseconds(500);
  const YAML::Node section = d.root ? d.root["launch"] : YAML::Node();
  if (!section) {
    plan.processes = default_processes(d, bin_dir);
    return plan;
  }
  if (!section.IsMap()) r.fail("launch", "expected a mapping with processes: [...]");
  r.check_keys(section, "launch", kLaunchKeys);
  if (section["grace_s"]) plan.grace = r.seconds(section["grace_s"], "launch.grace_s", kSeconds);
  if (section["port_timeout_s"])
    plan.port_timeout = r.seconds(section["port_timeout_s"], "launch.port_timeout_s", kSeconds);
  // The pause between two process starts (500 ms by default under DDS Security); at most 10 s.
  if (section["start_spacing_s"])
    plan.start_spacing =
        r.seconds(section["start_spacing_s"], "launch.start_spacing_s", Bounds::in(0.0, 10.0, "seconds"));
  if (!section["processes"]) r.fail("launch.processes", "missing (list the processes to run)");
  plan.processes = listed_processes(r, section["processes"], d, bin_dir);
  return plan;
}

}  // namespace uwb::launch
