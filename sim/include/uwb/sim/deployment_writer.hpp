// --write-deployment: the deployment file again, with every device's port pointing at its pty.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <uwb/config/deployment.hpp>

namespace uwb::sim {

// The document of `d` with devices[i].port = ports[i], and the paths that were relative to the
// original file (qos_profiles, calibrator.state_file, sim.ground_truth) made absolute.
std::string deployment_with_ports(const config::Deployment& d, const std::vector<std::string>& ports);

// Writes it atomically (temporary file, then rename). Throws std::runtime_error.
void write_deployment_with_ports(const config::Deployment& d, const std::vector<std::string>& ports,
                                 const std::filesystem::path& out);

}  // namespace uwb::sim
