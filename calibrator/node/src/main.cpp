// uwb_calibrator: inter-anchor ranges in, anchor maps out (CONTRACT.md section 4).
#include <fmt/format.h>

#include "uwb/calibrator_node/calibrator_node.hpp"
#include "uwb/dds/node_main.hpp"

int main(int argc, char** argv) {
  uwb::calibrator_node::CalibratorNode* node = nullptr;  // owned by run_node_main
  uwb::dds::NodeMainSpec spec;
  spec.program = "uwb_calibrator";
  spec.description =
      "uwb_calibrator: self-calibrates the anchor map from inter-anchor two-way ranging.\n"
      "Subscribes /uwb/calibration/command and /uwb/ranges (rounds, round != 0); publishes\n"
      "/uwb/anchors (uwb_msgs/msg/AnchorMap, transient local) and /uwb/calibration/status.\n"
      "Reads anchors: and calibrator: {dimensions, measurements_per_pair, estimate_bias, period_s,\n"
      "state_file, method: robust|paper, round_timeout_s} from --config.";
  spec.make_node = [&](uwb::dds::Participant& p, const uwb::config::Deployment& d) {
    auto owned = std::make_shared<uwb::calibrator_node::CalibratorNode>(p, d);
    node = owned.get();
    return std::static_pointer_cast<void>(owned);
  };
  spec.summary = [&] {
    const auto s = node->stats();
    return fmt::format("map {} | commands {} | rounds {} | maps {} | failed {} (timeouts {}, unknown commands {})",
                       s.calibration_id, s.commands, s.rounds, s.maps, s.failures, s.timeouts, s.unknown_commands);
  };
  return uwb::dds::run_node_main(argc, argv, spec);
}
