// The localizer's per-update logic, free of DDS: the anchor map in use, each tag's last update,
// the tag offset tracker and the anchor offset learner, from one tag update to its fix and back.
// The localizer node converts messages into the plain structs below, publishes the fixes that
// come out and logs what the outcomes say; everything that decides is here, tested alone.
//
// Not thread-safe: the owner serialises every call (the node holds one mutex around it; maps and
// ranges arrive on different DDS threads). Allocation-free per update once a tag has been seen
// and the caller's UpdateResult has grown to the largest update: a map change allocates.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "uwb/localization/anchor_offset_learner.hpp"
#include "uwb/localization/localizer.hpp"
#include "uwb/localization/tag_offset_tracker.hpp"
#include "uwb/localization/types.hpp"

namespace uwb::localization {

// An anchor map as received (uwb_msgs/AnchorMap without the message types).
struct AnchorMap {
  struct Anchor {
    std::uint16_t id = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // m^2, as published
    bool is_fixed = false;
    double range_offset_m = 0.0;
    double range_offset_variance_m2 = 0.0;  // 0 = not estimated
  };
  std::uint32_t calibration_id = 0;
  std::vector<Anchor> anchors;
};

// One range of a tag update (uwb_msgs/Range of kind ANCHOR_TAG).
struct TagRange {
  std::uint16_t responder = 0;  // the anchor
  double distance_m = 0.0;
  double stddev_m = 0.0;  // 0 = unknown (Options::default_range_stddev_m)
};

// One tag update: the ranges of one tag in one sample (uwb::dds::group_tag_updates).
struct TagUpdate {
  std::uint16_t tag = 0;
  double stamp_s = 0.0;  // 0 = unstamped: never dropped as stale
  std::vector<TagRange> ranges;
};

struct TagPipelineOptions {
  Options solver;
  // initial_sigma_m = 0: the tag's offset is not estimated, and nothing is learnt from the fixes
  // (the anchor offsets neither).
  TagOffsetOptions tag_offsets;
  bool learn_anchor_offsets = true;
  AnchorOffsetOptions anchor_offsets;
  // A tag's last stamp this far ahead of "now" means the clock was set back: its next update
  // starts over instead of being dropped as stale (uwb::dds::kClockSetBackS).
  double clock_set_back_s = 5.0;
  // How often (in the updates' stamps) an outcome says that a report of the learnt offsets is due:
  // per tag for its own offset, once for the anchors'.
  double report_period_s = 30.0;
};

// What the pipeline counted since it was made.
struct TagPipelineStats {
  std::uint64_t maps = 0;                   // anchor maps received
  std::uint64_t propagated_maps = 0;        // propagated maps taken (/uwb/anchors/propagated)
  std::uint64_t stale_propagated_maps = 0;  // propagated maps of an older calibration (ignored)
  std::uint64_t tag_updates = 0;            // per-tag groups of ranges received
  std::uint64_t fixes = 0;                  // tag updates fixed (each one a TagFix published)
  std::uint64_t no_map = 0;                 // tag updates before any map arrived
  std::uint64_t too_few_anchors = 0;        // tag updates with < 3 ranges to anchors of the map
  std::uint64_t unsolved = 0;               // the solver refused (unobservable, ambiguous, ...)
  std::uint64_t unknown_anchor_ranges = 0;  // ranges to anchors not in the map (ignored)
  std::uint64_t outliers_rejected = 0;      // fixes that left one range out
  std::uint64_t invalid_ranges = 0;         // NaN, infinite, <= 0 or beyond max_range_m (dropped)
  std::uint64_t duplicate_ranges = 0;       // a second range to the same anchor in one update (dropped)
  std::uint64_t stale_updates = 0;          // tag updates older than the tag's last one, or repeated (dropped)
  std::uint64_t maps_refused = 0;           // anchor maps with non-finite or repeated anchors (last map kept)
  std::uint64_t anchor_offset_fixes = 0;    // fixes the anchor offset learner learnt from (since its last reset)
  std::uint32_t calibration_id = 0;         // the (received, not propagated) map in use
};

// What take_map() did with a map.
struct MapOutcome {
  enum class Kind {
    kTaken,    // now the map in use
    kRefused,  // unusable (`problem`); the map in use is kept
    kStale,    // a propagated map older than the map in use: ignored
  };
  Kind kind = Kind::kTaken;
  std::string problem;  // kRefused: why, one line
  // A map in the calibration's gauge (no fixed anchor) has its covariances read as its shape
  // (shape_covariance.hpp): the largest anchor SD before and after, m.
  bool read_as_shape = false;
  double largest_sd_before_m = 0.0, largest_sd_after_m = 0.0;
  // kTaken, a received map: the calibration id of the map in use it is older than (a calibrator
  // restarted without its state file?). It is used all the same, as the newest received.
  std::optional<std::uint32_t> older_than;
  // kTaken: the anchor offset learner dropped what it had learnt from this many fixes (the
  // anchor set changed; new offsets alone are re-expressed, not dropped).
  std::optional<std::uint64_t> learnt_dropped;
};

// A map checked and read (prepare_map()), ready for take_map().
struct PreparedMap {
  std::uint32_t calibration_id = 0;
  MapOutcome outcome;  // kRefused with its problem, or how the covariances were read
  std::unordered_map<std::uint16_t, AnchorRange> anchors;         // id -> position, covariance, offset
  std::vector<AnchorOffsetLearner::MapAnchor> offsets;            // the map's order
};

// The outcome of one update; the caller keeps one and passes it to every update (its vectors
// keep their capacity: no allocation per update).
struct UpdateResult {
  enum class Outcome {
    kNoMap,          // no map yet
    kStale,          // out of order or repeated: dropped
    kTooFewAnchors,  // fewer than 3 usable ranges to anchors of the map
    kUnsolved,       // the solver gave no fix (fix.reason)
    kFixed,          // fix.ok: to publish, then learn_from()
  };
  Outcome outcome = Outcome::kNoMap;
  Fix fix;
  std::uint32_t calibration_id = 0;  // of the map the update was solved on
  std::vector<AnchorRange> ranges;   // the usable ranges to anchors of the map, as solved
  std::vector<std::uint16_t> seen;   // scratch: the anchors taken so far
};

// What learn_from() learnt, and which reports are due.
struct LearnOutcome {
  bool anchor_offsets_learnt = false;
  bool anchor_offsets_report_due = false;  // then anchor_offset_report()
  // The tag's offset state when the tracker learnt from the fix and a report of it is due.
  std::optional<TagOffsetTracker::State> tag_offset_report;
};

class TagPipeline {
 public:
  // Throws std::invalid_argument when the solver's or the anchor offset learner's options are
  // unusable.
  explicit TagPipeline(const TagPipelineOptions& options);

  const TagPipelineOptions& options() const noexcept { return options_; }
  const Localizer& solver() const noexcept { return solver_; }

  // The part of taking a map that reads nothing of the pipeline: its check and the reading of its
  // covariances (the costly part, for a large map). Needs no lock: the owner calls it before
  // taking its lock for take_map().
  static PreparedMap prepare_map(const AnchorMap& map);
  // A new anchor map (`propagated`: from /uwb/anchors/propagated, which is not ordered with the
  // received maps). A refused or stale map leaves the map in use as it was.
  MapOutcome take_map(PreparedMap map, bool propagated);
  MapOutcome take_map(const AnchorMap& map, bool propagated) { return take_map(prepare_map(map), propagated); }

  // One tag update against the map in use; `now_s` is the wall clock (the clock-set-back rule).
  void update(const TagUpdate& update, double now_s, UpdateResult& result);

  // Learns from a kFixed result of update() for the same tag update: after its fix went out, since
  // learning does not change the fix.
  LearnOutcome learn_from(const TagUpdate& update, const UpdateResult& result);

  // The learnt offsets of the map's anchors that have one (id, estimate), at stamp_s.
  std::vector<std::pair<std::uint16_t, AnchorOffsetLearner::Estimate>> anchor_offset_report(double stamp_s);

  const TagPipelineStats& stats() const noexcept { return stats_; }
  bool has_map() const noexcept { return has_map_; }
  std::uint32_t map_calibration_id() const noexcept { return map_calibration_id_; }
  std::size_t tags_seen() const noexcept { return last_update_.size(); }
  std::optional<TagOffsetTracker::State> tag_offset(std::uint16_t tag) const { return tag_offsets_.state(tag); }

 private:
  struct LastUpdate {
    double stamp_s = 0.0;                                  // stamp of the last update taken
    std::vector<std::pair<std::uint16_t, double>> ranges;  // its (anchor, distance) pairs
  };

  bool learns() const noexcept { return options_.tag_offsets.initial_sigma_m > 0.0; }
  bool take_stamp(const TagUpdate& update, double now_s);
  std::uint64_t collect_ranges(const TagUpdate& update, UpdateResult& result);
  void set_learner_map(const std::vector<AnchorOffsetLearner::MapAnchor>& offsets, MapOutcome& outcome);

  TagPipelineOptions options_;
  Localizer solver_;
  TagOffsetTracker tag_offsets_;     // per tag: the metres its ranges read long
  AnchorOffsetLearner anchor_offsets_;  // per anchor: what its ranges read long beyond the map's offset
  double anchor_offsets_reported_s_ = -1e300;
  std::vector<AnchorOffsetLearner::MapAnchor> map_offsets_;  // of the map in use, in the map's order

  bool has_map_ = false;
  std::uint32_t map_calibration_id_ = 0;
  std::unordered_map<std::uint16_t, AnchorRange> anchors_;  // id -> position, covariance, offset
  std::unordered_map<std::uint16_t, LastUpdate> last_update_;  // per tag
  std::unordered_map<std::uint16_t, double> tag_offset_reported_s_;  // per tag: its last offset report
  TagPipelineStats stats_;
};

// Why a map cannot be used (empty when it can): no anchors, an anchor twice, a non-finite
// position, covariance or range offset, a negative offset variance. A map from a faulty
// publisher must not replace the good one in use.
std::string map_problem(const AnchorMap& map);

}  // namespace uwb::localization
