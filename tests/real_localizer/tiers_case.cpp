#include "tiers_case.hpp"

#include "uwb/calibration/calibrator.hpp"
#include "uwb/calibrator_node/calibrator_node.hpp"
#include "uwb/localizer_node/localizer_node.hpp"

namespace uwb::real_data::tiers_case {

const TiersSplit& split() {
  static const TiersSplit s{{1, 2, 5, 6, 7}, {3, 4}};
  return s;
}

const TiersSet& tiers() {
  static const TiersSet set = load_tiers(std::string(UWB_REAL_DATA_DIR) + "/tiers_case4_test1");
  return set;
}

const config::Deployment& deployment() {
  static const config::Deployment d = tiers_tags_deployment(tiers(), split());
  return d;
}

const Maps& maps() {
  static const Maps m = [] {
    const TiersSet anchors = anchors_only(tiers(), split().anchors);
    const auto round = window_round(anchors, 0.0, kRoundS);
    Maps out;
    out.product = calibration::calibrate(anchors.anchors, round, calibrator_node::calibration_options(deployment()));
    out.simple = calibration::calibrate(anchors.anchors, round, least_squares(true));
    return out;
  }();
  return m;
}

ReplayConfig node_config() {
  ReplayConfig c;
  c.options = localizer_node::solver_options(deployment());
  c.offset = TagOffset::kTracked;
  c.tracker = localizer_node::tag_offset_options(deployment());
  c.learn_anchor_offsets = deployment().range_model.offset_sigma_m > 0.0;
  c.learner = localizer_node::anchor_offset_options(deployment());
  return c;
}

ReplayConfig simple_config() {
  ReplayConfig c;
  c.options.dimensions = 2;
  c.options.tag_height = deployment().localizer.tag_height;
  c.options.systematic_sigma_m = 1.0;
  c.options.reject_outliers = false;
  c.options.check_mirror = false;
  c.options.refuse_ambiguous = false;
  c.offset = TagOffset::kPerUpdate;
  c.tracker.initial_sigma_m = 100.0;
  return c;
}

const Runs& runs() {
  static const Runs r = [] {
    Runs out;
    out.product = tag_run(tiers(), as_the_localizer_reads(maps().product.anchors), split());
    out.simple = tag_run(tiers(), positions_only(maps().simple.anchors), split());
    out.product_score = replay(out.product, node_config());
    out.simple_score = replay(out.simple, simple_config());
    out.gauge = tag_run(tiers(), maps().product.anchors, split());
    out.gauge_score = replay(out.gauge, node_config());
    return out;
  }();
  return r;
}

}  // namespace uwb::real_data::tiers_case
