// The localizer participant: anchor maps plus anchor-tag ranges in, tag fixes out.
//
// Subscribes /uwb/anchors (transient local: the current map arrives on start) and /uwb/ranges;
// publishes a TagFix on /uwb/tags and a geometry_msgs/PoseWithCovarianceStamped per tag on
// /uwb/tags/tag_<hex4>/pose. Always uses the newest map, and keeps the last one when the
// calibrator goes away. With localizer.use_propagated_map (the default) it also takes the maps
// the calibrator propagates with odometry between calibrations (/uwb/anchors/propagated), each
// newer than the calibration it came from; a propagated map older than the map in use is ignored.
// Constructed on a uwb::dds::Participant, which may wrap an application's
// own DomainParticipant: the node creates and deletes only its own entities.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <utility>
#include <vector>

#include <geometry_msgs/msg/PoseWithCovarianceStampedPubSubTypes.h>
#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "uwb/config/deployment.hpp"
#include "uwb/dds/diagnostics.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/writer.hpp"
#include "uwb/localization/anchor_offset_learner.hpp"
#include "uwb/localization/localizer.hpp"
#include "uwb/localization/tag_offset_tracker.hpp"
#include "uwb/dds/tag_shards.hpp"
#include "uwb/localizer_node/shard_handover.hpp"
#include "uwb/localizer_node/shard_serving.hpp"
#include "uwb/localizer_node/tag_pose_writers.hpp"
#include "uwb/localizer_node/tag_tf.hpp"

namespace uwb::localizer_node {

struct Stats {
  uint64_t maps = 0;                   // anchor maps received
  uint64_t propagated_maps = 0;        // propagated maps taken (/uwb/anchors/propagated)
  uint64_t stale_propagated_maps = 0;  // propagated maps of an older calibration (ignored)
  uint64_t tag_updates = 0;            // per-tag groups of ranges received
  uint64_t fixes = 0;                  // TagFix published
  uint64_t no_map = 0;                 // tag updates before any map arrived
  uint64_t too_few_anchors = 0;        // tag updates with < 3 ranges to anchors of the map
  uint64_t unsolved = 0;               // the solver refused (unobservable, ambiguous, ...)
  uint64_t unknown_anchor_ranges = 0;  // ranges to anchors not in the map (ignored)
  uint64_t outliers_rejected = 0;      // fixes that left one range out
  uint64_t ignored_ranges = 0;         // anchor-anchor ranges on /uwb/ranges (not ours)
  uint64_t invalid_ranges = 0;         // NaN, infinite, <= 0 or beyond max_range_m (dropped)
  uint64_t duplicate_ranges = 0;       // a second range to the same anchor in one update (dropped)
  uint64_t stale_updates = 0;          // tag updates older than the tag's last one, or repeated (dropped)
  uint64_t maps_refused = 0;           // anchor maps with non-finite or repeated anchors (last map kept)
  uint64_t not_served = 0;             // tag updates of another shard's tags (sharded: left to it)
  uint64_t anchor_offset_fixes = 0;    // fixes the anchor offset learner learnt from (since its last reset)
  uint32_t calibration_id = 0;         // the map in use
};

class LocalizerNode {
 public:
  // `shard`: this process's share of the tags when localizer.shards > 1 (0..shards-1).
  LocalizerNode(dds::Participant& participant, const config::Deployment& deployment, int shard = 0);
  ~LocalizerNode();
  LocalizerNode(const LocalizerNode&) = delete;
  LocalizerNode& operator=(const LocalizerNode&) = delete;

  Stats stats() const;

 private:
  struct Map;
  void on_map(const uwb_msgs::msg::AnchorMap& msg, bool propagated);
  void on_ranges(const uwb_msgs::msg::RangeArray& msg);
  struct RangeCounts {
    uint64_t invalid = 0, duplicate = 0, unknown = 0;
  };
  RangeCounts collect_ranges(const std::vector<const uwb_msgs::msg::Range*>& ranges, const Map& map,
                             std::vector<localization::AnchorRange>& input) const;
  bool take_stamp(uint16_t tag, double stamp_s, const std::vector<const uwb_msgs::msg::Range*>& ranges);
  void on_tag_update(uint16_t tag, const std::vector<const uwb_msgs::msg::Range*>& ranges,
                     const builtin_interfaces::msg::Time& stamp, const Map& map,
                     std::vector<localization::AnchorRange>& input);
  // Solves with the tag's offset prior from offsets_ and the anchors' learnt offsets from
  // anchor_offsets_ (`ranges`: the input with those applied, as solved).
  localization::Fix solve_with_offset(uint16_t tag, double stamp_s, std::vector<localization::AnchorRange>& ranges);
  // Feeds a published fix back to both (after its TagFix is written: it does not change the fix).
  void learn_from(uint16_t tag, double stamp_s, const std::vector<localization::AnchorRange>& ranges,
                  const localization::Fix& fix);
  // Gives the anchor offset learner the map in use (it resets when the anchors or their offsets
  // changed). Called with mutex_ held; takes offset_mutex_ (always in that order).
  void set_learner_map(const std::vector<localization::AnchorOffsetLearner::MapAnchor>& anchors,
                       uint32_t calibration_id);
  // Now and then: the learnt anchor offsets in the log. offset_mutex_ held.
  void log_anchor_offsets(double stamp_s);
  void publish_fix(uint16_t tag, const builtin_interfaces::msg::Time& stamp, const localization::Fix& fix,
                   uint32_t calibration_id);
  std::vector<dds::Diagnostic> diagnostics();  // on the diagnostics publisher's thread
  // Sharded: the range reader's filter and the log follow the shards alive.
  void on_shards_alive(dds::ShardMask alive);
  bool serves(uint16_t tag, double stamp_s) { return shards_ == 1 || handover_.serves(tag, stamp_s); }

  dds::Participant& participant_;
  const std::string network_;
  const localization::Localizer solver_;
  const int shard_;
  const int shards_;
  std::atomic<dds::ShardMask> shards_alive_;
  ShardHandover handover_;  // sharded: which updates are ours (ShardServing keeps it current)
  static constexpr double kOffsetLogPeriodS = 30.0;  // log each tag's offset estimate this often
  std::mutex offset_mutex_;  // guards offsets_, anchor_offsets_ and the log stamps
  localization::TagOffsetTracker offsets_;           // per tag: the metres its ranges read long
  std::unordered_map<uint16_t, double> offset_logged_s_;  // stamp of each tag's last offset log line
  // Per anchor: what its ranges read long beyond the map's offset, learnt from the fixes.
  const bool learn_anchor_offsets_;
  localization::AnchorOffsetLearner anchor_offsets_;
  double anchor_offsets_logged_s_ = -1e300;          // stamp of the last learnt-offsets log line
  std::vector<uint16_t> map_anchor_ids_;             // of the learner's map, for the log
  std::atomic<uint64_t> anchor_offset_fixes_{0};     // Stats::anchor_offset_fixes

  mutable std::mutex mutex_;  // guards map_, stats_, last_update_, sharding_
  std::shared_ptr<const Map> map_;
  Stats stats_;
  struct LastUpdate {
    double stamp_s = 0.0;                               // stamp of the last update taken
    std::vector<std::pair<uint16_t, float>> ranges;     // its (anchor, distance) pairs
  };
  std::unordered_map<uint16_t, LastUpdate> last_update_;  // per tag

  dds::Writer<uwb_msgs::msg::TagFixPubSubType> fix_writer_;
  TagPoseWriters pose_writers_;
  std::unique_ptr<TagTf> tag_tf_;  // with tf.tags: each fix on /tf
  // Readers last: they start calling back as soon as they exist, and stop first on destruction.
  dds::Reader<uwb_msgs::msg::AnchorMapPubSubType> map_reader_;
  dds::Reader<uwb_msgs::msg::RangeArrayPubSubType> range_reader_;
  std::unique_ptr<dds::Reader<uwb_msgs::msg::AnchorMapPubSubType>> propagated_reader_;
  std::unique_ptr<ShardServing> sharding_;  // localizer.shards > 1; under mutex_ (on_map)
  Stats diagnosed_;  // the counters at the last diagnostics (the publisher's thread only)
  std::chrono::steady_clock::time_point diagnosed_at_{std::chrono::steady_clock::now()};
  std::unique_ptr<dds::DiagnosticsPublisher> diagnostics_;  // last: stops first
};

// Options for the solver from the deployment's localizer: and range_model: sections.
localization::Options solver_options(const config::Deployment& deployment);
// The tag offset tracker's options from range_model: (offset_sigma_m = 0: no tag offset).
localization::TagOffsetOptions tag_offset_options(const config::Deployment& deployment);
// The anchor offset learner's options from range_model: (offset_sigma_m = 0: not learnt).
localization::AnchorOffsetOptions anchor_offset_options(const config::Deployment& deployment);

}  // namespace uwb::localizer_node
