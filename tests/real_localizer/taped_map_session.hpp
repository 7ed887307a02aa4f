// The calibrator's refinement of a taped map, in process, as the calibrator node runs it: every
// tag update goes to a MapRefiner, every refine_period_s of stamps it refines, and a refined map
// that moved something beyond its sigma (and, with `trial`, passed its MapTrial on the updates
// after it) becomes the map the localizer uses (ReplayConfig::map_for).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "real_data.hpp"
#include "rigid_alignment.hpp"
#include "replay.hpp"
#include "uwb/calibration/map_refiner.hpp"
#include "uwb/calibration/map_trial.hpp"

namespace uwb::real_data {

// The ranges' anchors as `map` has them: positions, covariances and range offsets.
void use_map(const std::vector<calibration::AnchorEstimate>& map, std::vector<localization::AnchorRange>& ranges);

// The localizer node's options for the LIAS deployment (tag_height 0.971, range_model defaults),
// in `dimensions`, as the replay takes them (tag offset tracked, anchor offsets learnt).
ReplayConfig lias_node_config(int dimensions);

// Every anchor of the run moved `error_m` in a random horizontal direction (seeded): a tape survey.
std::vector<calibration::AnchorEstimate> taped_map(const Run& run, double error_m, double sigma_m, unsigned seed);

// The refiner options the calibrator node derives from the LIAS deployments (2-D anchors, 3-D tags
// at tag_height 0.971 with the localizer's 0.3 m height prior, range_model defaults).
calibration::RefinerOptions lias_refiner_options();

class TapedMapSession {
 public:
  TapedMapSession(std::vector<calibration::AnchorEstimate> map, const calibration::RefinerOptions& options,
                  double refine_period_s, bool trial = true);

  // The hook for ReplayConfig::map_for.
  ReplayConfig::MapHook hook();

  const std::vector<calibration::AnchorEstimate>& map() const { return map_; }
  int maps_published() const { return published_; }
  // Every map the localizer was given, with the stamp from which it was in use (the first: the tape).
  struct InUse {
    double from_s = 0.0;
    std::vector<calibration::AnchorEstimate> map;
  };
  const std::vector<InUse>& history() const { return history_; }

 private:
  std::optional<std::vector<localization::AnchorOffsetLearner::MapAnchor>> on_update(
      const TagUpdate& u, std::vector<localization::AnchorRange>& ranges);

  calibration::MapRefiner refiner_;
  std::optional<calibration::MapTrial> trial_;  // a refined map goes out once it passed its trial
  std::vector<calibration::AnchorEstimate> map_;
  double period_s_;
  double last_refine_s_ = -1.0;
  int published_ = 0;
  std::vector<InUse> history_;
};

// Mean horizontal distance of the map's anchors from the run's surveyed ones.
double mean_anchor_error(const Run& run, const std::vector<calibration::AnchorEstimate>& map);

// The survey's frame: the best rigid motion of the surveyed anchors onto the taped ones. A map
// refined from ranges lies in it; the truth moved by it is the truth in that frame.
test::Rigid2d survey_frame(const Run& run, const std::vector<calibration::AnchorEstimate>& taped);

// The survey's own frame error: the mean distance the best rigid motion of the surveyed anchors
// onto the taped ones moves them. No range sees a rigid motion, so a map refined from ranges
// keeps it (in a survey's frame the prior decides it).
double frame_error(const Run& run, const std::vector<calibration::AnchorEstimate>& taped);

// ... after the best 2-D rigid alignment onto them: the map's shape, which the tags see.
double aligned_anchor_error(const Run& run, const std::vector<calibration::AnchorEstimate>& map);

}  // namespace uwb::real_data
