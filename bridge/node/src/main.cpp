// uwb_bridge: the serial devices of the deployment, on DDS (docs/interfaces.md: deployment file,
// serial protocols, topics).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "uwb/bridge_node/bridge_node.hpp"
#include "uwb/dds/node_main.hpp"

int main(int argc, char** argv) {
  uwb::bridge_node::BridgeNode* node = nullptr;  // owned by run_node_main
  std::vector<std::string> ports;
  uwb::dds::NodeMainSpec spec;
  spec.program = "uwb_bridge";
  spec.description =
      "uwb_bridge: owns the DWM1001 serial devices of the deployment's devices: (tiers-autocal,\n"
      "pans-shell, pans-tlv), publishes every calibration round and tag update on /uwb/ranges\n"
      "(uwb_msgs/msg/RangeArray), and executes START/ABORT from /uwb/calibration/command on the\n"
      "origin anchor's device. Unplugged or missing devices are reopened with backoff.";
  spec.add_options = [&](CLI::App& cli) {
    cli.add_option("--device", ports, "Only this port of devices: (repeatable); default: every device");
  };
  spec.make_node = [&](uwb::dds::Participant& p, const uwb::config::Deployment& d) {
    for (std::string& port : ports) port = std::filesystem::absolute(port).lexically_normal().string();
    auto owned = std::make_shared<uwb::bridge_node::BridgeNode>(p, d, ports);
    node = owned.get();
    return std::static_pointer_cast<void>(owned);
  };
  spec.summary = [&] {
    const auto s = node->stats();
    std::string line =
        fmt::format("rounds {} | tag updates {} | START {} (held {}, refused {}, repeats {}) | failed rounds {} | "
                    "unknown commands {}",
                    s.rounds_published, s.tag_updates_published, s.starts, s.starts_held, s.starts_refused,
                    s.starts_repeated, s.round_failures, s.unknown_commands);
    for (const auto& d : node->device_summaries()) line += " | " + d;
    return line;
  };
  return uwb::dds::run_node_main(argc, argv, spec);
}
