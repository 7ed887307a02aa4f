// The calibrator's refinement of its map from the tags' streamed ranges (round 0 on /uwb/ranges),
// DDS-free: the node hands it every map it publishes and every tag update; the update whose stamp
// is calibrator.refine_period_s past the last refinement's runs the next one, and a refined map
// worth publishing (MapRefiner::moved_beyond_sigma) comes back. Driven by the stamps alone, so a
// replay of the same ranges gives the same maps. Anchors whose robots report odometry, or that the
// last round found moved, are held (not refined from tags). Thread-safe.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "uwb/calibration/map_refiner.hpp"
#include "uwb/config/deployment.hpp"

namespace uwb::calibrator_node {

struct RefinementStats {
  uint64_t tag_updates = 0;   // taken while a map was there to refine
  uint64_t counted = 0;       // of them, counted (their tag had moved: see MapRefiner::add)
  uint64_t refinements = 0;   // refine() runs that succeeded
  uint64_t refined_maps = 0;  // ... and moved something beyond its sigma (published)
  uint64_t failed = 0;
  std::string last;           // what the last refinement did, for the status and the log
};

// The refiner's options from the deployment (calibrator:, localizer:, range_model:).
calibration::RefinerOptions refiner_options(const config::Deployment& deployment);

// The survey as a first map: every anchor's position (fixed ones exact, the others with their
// position_sigma_m), offsets unknown; nullopt unless every anchor has a position.
std::optional<std::vector<calibration::AnchorEstimate>> survey_map(const config::Deployment& deployment);

class TagRefinement {
 public:
  explicit TagRefinement(const config::Deployment& deployment);

  bool enabled() const { return period_s_ > 0.0; }

  // A map was published (a round's, the survey, the state file's, a refined one is not passed
  // here): the refiner starts from it. `joint`: Result::joint_covariance when the map has one.
  void on_map(const std::vector<calibration::AnchorEstimate>& map, const Eigen::MatrixXd* joint);
  // A round in a surveyed frame: its ranges (less the pairs the round's solve discounted as NLOS)
  // fused with the current map, so that the map stays in the survey's frame (a round alone would
  // put it in the gauge's). nullopt when the fusion fails (the caller publishes the round's map).
  std::optional<std::vector<calibration::AnchorEstimate>> fuse_round(const std::vector<calibration::PairRange>& pairs,
                                                                     const calibration::Result& round, std::string& note);
  // Takes the update; true when it makes a refinement due (then call refine()).
  bool on_tag_update(const calibration::TagUpdate& update);
  // Runs the refinement that is due; returns the refined map to publish if it moved something
  // beyond its sigma from `published`. `note` says what it did (also when nothing is published).
  std::optional<std::vector<calibration::AnchorEstimate>> refine(const std::vector<calibration::AnchorEstimate>& published,
                                                                  std::string& note);

  RefinementStats stats() const;
  // The refiner's belief of the devices' offsets, common value included (MapRefiner::carried_offsets);
  // empty while disabled or without a map.
  std::vector<calibration::CarriedOffset> carried_offsets() const;

 private:
  std::vector<uint16_t> moved_since(const std::vector<calibration::AnchorEstimate>& map) const;
  static std::string describe(const calibration::Refinement& r, const std::vector<calibration::AnchorEstimate>& before);

  const double period_s_;
  std::vector<uint16_t> carried_;  // anchors with an odometry_topic
  mutable std::mutex mutex_;
  calibration::MapRefiner refiner_;
  std::vector<calibration::AnchorEstimate> last_reset_;
  double latest_stamp_s_ = 0.0;
  double last_refine_s_ = 0.0;
  RefinementStats stats_;
};

}  // namespace uwb::calibrator_node
