// uwb_calibrator: inter-anchor ranges in, anchor maps out (docs/interfaces.md, Calibration behaviour).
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
      "state_file, method: robust|paper, round_timeout_s, odometry} from --config. With\n"
      "anchors[].odometry_topic (nav_msgs/msg/Odometry of the robot carrying the anchor) it propagates\n"
      "the map between calibrations on /uwb/anchors/propagated and requests a round when the\n"
      "propagated uncertainty passes calibrator.odometry.trigger_sigma_m.";
  spec.make_node = [&](uwb::dds::Participant& p, const uwb::config::Deployment& d) {
    auto owned = std::make_shared<uwb::calibrator_node::CalibratorNode>(p, d);
    node = owned.get();
    return std::static_pointer_cast<void>(owned);
  };
  spec.summary = [&] {
    const auto s = node->stats();
    std::string line =
        fmt::format("map {} | commands {} | rounds {} | maps {} | failed {} (timeouts {}, unknown commands {}) "
                    "| dropped: ranges {}, stale rounds {}",
                    s.calibration_id, s.commands, s.rounds, s.maps, s.failures, s.timeouts, s.unknown_commands,
                    s.ranges_dropped, s.stale_rounds);
    if (const auto o = node->odometry_stats())
      line += fmt::format(" | odometry {} (dropped {}) | propagated maps {} | max sigma {:.3f} m | triggered {}",
                          o->messages, o->rejected, o->propagated_maps, o->max_sigma_m, s.odometry_triggers);
    return line;
  };
  return uwb::dds::run_node_main(argc, argv, spec);
}
