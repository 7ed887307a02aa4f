// Issue #25's scenario on the TIERS recording, shared by the library replay (tiers_robots_test)
// and the run through uwb_localizer (tiers_dds_test): robots 1, 2, 5, 6, 7 are anchors,
// calibrated from their own ranges of the first 4 s with the options uwb_calibrator derives from
// the deployment; robots 3 and 4 are tags, fixed as uwb_localizer runs the library; beside them
// the simple fit (a least-squares map with one common bias, each update's position and tag
// offset by least squares).
#pragma once

#include "replay.hpp"
#include "tiers_tags.hpp"
#include "uwb/calibration/types.hpp"

namespace uwb::real_data::tiers_case {

inline constexpr double kRoundS = 4.0;  // the calibration round: the anchors' samples of [0, 4 s)

const TiersSplit& split();
const TiersSet& tiers();
const config::Deployment& deployment();  // domain 0; tiers_tags_yaml() gives it for another

struct Maps {
  calibration::Result product, simple;
};
const Maps& maps();

// As uwb_localizer runs the library with deployment() (localizer_node.cpp).
ReplayConfig node_config();
// Each update's position and tag offset by plain least squares: equal weights, the offset free
// (a prior of 100 m), nothing left out, over the map's positions alone.
ReplayConfig simple_config();

struct Runs {
  Run product, simple;  // the tags' updates against each map (simple: its positions alone)
  Score product_score, simple_score;
  // The product with the map's covariances taken as published, in the calibration's gauge (as
  // uwb_localizer did before it read a gauge map as its shape).
  Run gauge;
  Score gauge_score;
};
const Runs& runs();

}  // namespace uwb::real_data::tiers_case
