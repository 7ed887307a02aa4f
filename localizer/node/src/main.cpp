// uwb_localizer: anchor maps plus tag ranges in, tag fixes out (docs/interfaces.md, Localization behaviour).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "uwb/dds/node_main.hpp"
#include "uwb/localizer_node/localizer_node.hpp"

int main(int argc, char** argv) {
  uwb::localizer_node::LocalizerNode* node = nullptr;  // owned by run_node_main
  int shard = 0;
  uwb::dds::NodeMainSpec spec;
  spec.program = "uwb_localizer";
  spec.description =
      "uwb_localizer: multilaterates tags against the newest anchor map.\n"
      "Subscribes /uwb/anchors and /uwb/ranges; publishes /uwb/tags (uwb_msgs/msg/TagFix) and\n"
      "/uwb/tags/tag_<hex4>/pose (geometry_msgs/msg/PoseWithCovarianceStamped).\n"
      "Reads domain_id, network, qos_profiles, localizer: {dimensions, tag_height,\n"
      "height_prior_sigma_m, shards} and range_model: from --config.\n"
      "With localizer.shards: N, N processes share the tags, each started with --shard K.";
  spec.add_options = [&](CLI::App& cli) {
    cli.add_option("--shard", shard, "this process's share of the tags, 0..localizer.shards-1")->check(CLI::NonNegativeNumber);
  };
  spec.make_node = [&](uwb::dds::Participant& p, const uwb::config::Deployment& d) {
    auto owned = std::make_shared<uwb::localizer_node::LocalizerNode>(p, d, shard);
    node = owned.get();
    return std::static_pointer_cast<void>(owned);
  };
  spec.summary = [&] {
    const auto s = node->stats();
    return fmt::format(
        "map {} | tag updates {} | fixes {} | no map {} | <3 anchors {} | unsolved {} | unknown-anchor ranges {} "
        "| outliers left out {} | dropped: invalid ranges {}, duplicate ranges {}, stale updates {}, bad maps {}"
        "{}",
        s.calibration_id, s.tag_updates, s.fixes, s.no_map, s.too_few_anchors, s.unsolved, s.unknown_anchor_ranges,
        s.outliers_rejected, s.invalid_ranges, s.duplicate_ranges, s.stale_updates, s.maps_refused,
        s.not_served > 0 ? fmt::format(" | other shards' tag updates {}", s.not_served) : std::string());
  };
  return uwb::dds::run_node_main(argc, argv, spec);
}
