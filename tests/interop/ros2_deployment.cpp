#include "ros2_deployment.hpp"

#include <map>

namespace uwb::interop {

std::string planar_deployment_yaml(int domain_id, const std::string& network, size_t anchors,
                                   double round_timeout_s) {
  std::string yaml = "domain_id: " + std::to_string(domain_id) + "\nnetwork: " + network + "\nanchors:\n";
  for (size_t i = 1; i <= anchors; ++i) yaml += "  - id: " + std::to_string(i) + "\n";
  yaml += "calibrator:\n  dimensions: 2\n  period_s: 0\n  round_timeout_s: " + std::to_string(round_timeout_s) +
          "\nlocalizer:\n  dimensions: 2\n  tag_height: 0.0\n";
  return yaml;
}

Ros2Deployment::Ros2Deployment(int domain_id, const std::string& deployment_yaml, Processes processes)
    : dir_("ros2_client") {
  const std::string config = dir_.write("deployment.yaml", deployment_yaml);
  const std::map<std::string, std::string> env = {{"ROS_DOMAIN_ID", std::to_string(domain_id)},
                                                  {"ROS_LOCALHOST_ONLY", "1"}};
  std::vector<std::string> names;
  if (processes.calibrator) names.push_back("uwb_calibrator");
  if (processes.localizer) names.push_back("uwb_localizer");
  for (const std::string& name : names)
    processes_.emplace_back(name, std::make_unique<test::Process>(name, std::vector<std::string>{"--config", config},
                                                                   dir_.file(name + ".log"), env));
}

Ros2Deployment::~Ros2Deployment() = default;

int Ros2Deployment::process_count() const { return static_cast<int>(processes_.size()); }

bool Ros2Deployment::wait_until_running(std::chrono::milliseconds timeout) {
  return test::eventually(
      [&] {
        for (auto& [name, process] : processes_)
          if (process->output().find("running on domain") == std::string::npos) return false;
        return true;
      },
      timeout);
}

bool Ros2Deployment::running() {
  for (auto& [name, process] : processes_)
    if (!process->running()) return false;
  return true;
}

std::string Ros2Deployment::output() const {
  std::string out;
  for (const auto& [name, process] : processes_) out += "--- " + name + ":\n" + process->output();
  return out;
}

bool Ros2Deployment::stop() {
  bool clean = true;
  for (auto& [name, process] : processes_)
    if (process->stop() != 0) clean = false;
  return clean;
}

}  // namespace uwb::interop
