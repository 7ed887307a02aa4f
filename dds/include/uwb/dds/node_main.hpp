// The main() of a participant executable: parse --config, load the deployment (one-line reason
// and exit 2 when it is wrong), join the domain, run the node until SIGINT/SIGTERM.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "uwb/app/cli.hpp"
#include "uwb/dds/participant.hpp"

namespace uwb::dds {

struct NodeMainSpec {
  const char* program;      // "uwb_localizer"
  const char* description;  // the --help text
  // Adds the executable's own options (optional).
  std::function<void(CLI::App&)> add_options;
  // Builds the node on the participant; throws std::exception with a reason to refuse.
  std::function<std::shared_ptr<void>(Participant&, const config::Deployment&)> make_node;
  // Logged every `summary_period` (optional).
  std::function<std::string()> summary;
  std::chrono::seconds summary_period{10};
};

// Parses the command line, loads the deployment and runs the node until SIGINT/SIGTERM; returns
// main()'s status (exits 2 with one line on a bad command line or deployment file).
int run_node_main(int argc, char** argv, const NodeMainSpec& spec);

}  // namespace uwb::dds
