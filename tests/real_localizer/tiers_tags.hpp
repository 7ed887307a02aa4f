// The TIERS recording (tests/data/real/tiers_case4_test1) split into anchors and tags, end to end:
// some robots are anchors, calibrated from their own ranges among themselves; the others are
// tags, whose ranges to those anchors become tag updates against the calibrated map. The truth
// (motion capture) is put into the map's frame by the best 2-D rigid transform fitted on the
// anchors alone, so a tag's horizontal error is what it would be in the mocap frame.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "real_data.hpp"
#include "tiers_data.hpp"
#include "uwb/calibration/types.hpp"
#include "uwb/config/deployment.hpp"

namespace uwb::real_data {

struct TiersSplit {
  std::vector<std::uint16_t> anchors;
  std::vector<std::uint16_t> tags;
  double update_period_s = 0.15;  // one update per tag per period: the latest range to each anchor
  int min_ranges = 3;             // fewer ranges at an update time: no update (nothing to fix)
};

// The recording as the anchors alone see it: their specs and their samples among themselves (so
// window_round() of it is a calibration round of the anchors' own ranges).
TiersSet anchors_only(const TiersSet& set, const std::vector<std::uint16_t>& anchors);

// A deployment of the split as a team would write it: the anchors with their heights (deploy.yaml),
// the localizer in 2-D at the tags' mean height, everything else the defaults (estimate_bias
// true, range_model 0.07 / 0.06 m).
std::string tiers_tags_yaml(const TiersSet& set, const TiersSplit& split, int domain_id = 0);
config::Deployment tiers_tags_deployment(const TiersSet& set, const TiersSplit& split);

// The map's positions alone: no covariance, no range offsets (what a plain fit takes).
std::vector<calibration::AnchorEstimate> positions_only(std::vector<calibration::AnchorEstimate> map);

// The map's covariances as uwb_localizer reads them: a map in the calibration's gauge (no fixed
// anchor) as its shape (uwb/localization/shape_covariance.hpp), any other as it is.
std::vector<calibration::AnchorEstimate> as_the_localizer_reads(std::vector<calibration::AnchorEstimate> map);

// The tags' updates against `map` (positions, covariances and range offsets as the calibrator
// publishes them), every update_period_s from the first sample on, each holding the latest range
// to every anchor heard so far (stddev unknown: 0). TagUpdate::truth is the tag's motion-capture
// position taken into the map's frame; its z the tag's.
Run tag_run(const TiersSet& set, const std::vector<calibration::AnchorEstimate>& map, const TiersSplit& split);

}  // namespace uwb::real_data
