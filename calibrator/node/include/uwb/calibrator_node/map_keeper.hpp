// The calibrator's one belief of the map, DDS-free: the anchors' positions, the devices' range
// offsets and their joint covariance (MapRefiner's belief, on the ranges' clock), the map that is
// published, and the calibration_id sequence. Everything that can change the map comes in here:
//
//   start()          the state file's map, else the deployment's survey, else nothing (wait for a round);
//   accept_round()   a solved inter-anchor round: in a surveyed frame its ranges are fused with the
//                    belief as a prior (the map stays in the survey's frame), otherwise its map in
//                    the calibration's gauge becomes the belief;
//   on_tag_update()  the tags' streamed ranges: the belief takes them all, refines itself every
//                    calibrator.refine_period_s of stamps, and a refined map goes out only once it
//                    passed its trial (MapTrial) on the tag updates after it.
//
// Every published map is the belief's mean and covariance at that moment, with the next
// calibration_id. The node holds one lock around a call and the publication of what it returns,
// so maps reach the state file and the wire in the order of their ids. Thread-safe.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "uwb/calibration/calibrator.hpp"
#include "uwb/calibration/map_refiner.hpp"
#include "uwb/calibration/map_trial.hpp"
#include "uwb/calibrator_node/state_file.hpp"
#include "uwb/config/deployment.hpp"

namespace uwb::calibrator_node {

struct KeeperStats {
  uint64_t tag_updates = 0;   // taken while there was a map to refine
  uint64_t counted = 0;       // of them, counted by the refiner (their tag had moved: MapRefiner::add)
  uint64_t refinements = 0;   // refinements that succeeded
  uint64_t candidates = 0;    // ... and moved something beyond its sigma (put on trial)
  uint64_t refined_maps = 0;  // candidates that passed their trial (published)
  uint64_t held_back = 0;     // candidates that failed it (not published)
  uint64_t failed = 0;        // refinements that failed
  std::string last;           // what the last refinement or trial did, for the status and the log
};

// The refiner's options from the deployment (calibrator:, localizer:, range_model:).
calibration::RefinerOptions refiner_options(const config::Deployment& deployment);

// The survey as a first map: every anchor's position (fixed ones exact, the others with their
// position_sigma_m), offsets unknown; nullopt unless every anchor has a position.
std::optional<std::vector<calibration::AnchorEstimate>> survey_map(const config::Deployment& deployment);

// What a round's solve starts from: the map's positions (seed and mirror choice) and each device's
// offset with its variance at the round's stamp. Empty before the first map.
struct RoundPrior {
  std::vector<calibration::AnchorPosition> positions;
  std::vector<calibration::CarriedOffset> offsets;
};

class MapKeeper {
 public:
  explicit MapKeeper(const config::Deployment& deployment);

  // The first map: `restored` (the state file's) when it holds this deployment's anchors, else the
  // survey. calibration_id continues after the restored one either way. `note` says what was done.
  std::optional<StoredMap> start(std::optional<StoredMap> restored, double wall_s, std::string& note);

  std::optional<StoredMap> current() const;
  uint32_t last_id() const;
  bool refines() const { return period_s_ > 0.0; }
  bool surveyed_frame() const { return surveyed_frame_; }

  RoundPrior round_prior(double round_stamp_s, double wall_s) const;

  // A solved round (result.ok). Returns the map to publish; nullopt when the round cannot be
  // fused with a surveyed map (then it is refused: `note` says why, and the map stays as it was).
  std::optional<StoredMap> accept_round(const std::vector<calibration::PairRange>& pairs,
                                        const calibration::Result& result, uint32_t request_id, double round_stamp_s,
                                        double wall_s, std::string& note);

  // A tag update. Returns a refined map to publish when one passed its trial with this update;
  // `note` is set when a refinement ran or a trial ended (also when nothing is published).
  std::optional<StoredMap> on_tag_update(const calibration::TagUpdate& update, double wall_s, std::string& note);

  KeeperStats stats() const;

 private:
  StoredMap publish(std::vector<calibration::AnchorEstimate> anchors, Eigen::MatrixXd joint, uint32_t request_id,
                    double residual_rms, double wall_s);  // mutex_ held
  void reset_belief(const StoredMap& map);                 // mutex_ held
  std::vector<uint16_t> moved_since(const std::vector<calibration::AnchorEstimate>& map) const;
  void refine(std::string& note);                           // mutex_ held
  std::optional<StoredMap> end_trial(calibration::MapTrial::Verdict verdict, double wall_s, std::string& note);

  const double period_s_;
  const bool surveyed_frame_;  // every anchor surveyed, none fixed: rounds fuse into that frame
  const std::vector<calibration::AnchorSpec> specs_;
  const std::optional<std::vector<calibration::AnchorEstimate>> survey_;
  std::vector<uint16_t> on_robots_;  // anchors with an odometry_topic: robots move them, tags must not

  mutable std::mutex mutex_;
  calibration::MapRefiner refiner_;
  calibration::MapTrial trial_;
  std::optional<StoredMap> current_;
  uint32_t last_id_ = 0;
  double latest_stamp_s_ = 0.0;  // newest tag update's stamp (the ranges' clock)
  bool refine_clock_started_ = false;
  double last_refine_s_ = 0.0;
  KeeperStats stats_;
};

}  // namespace uwb::calibrator_node
