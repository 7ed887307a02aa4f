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
#include <string>
#include <vector>

#include <geometry_msgs/msg/PoseWithCovarianceStampedPubSubTypes.h>
#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "uwb/config/deployment.hpp"
#include "uwb/dds/diagnostics.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/writer.hpp"
#include "uwb/localization/tag_pipeline.hpp"
#include "uwb/dds/tag_shards.hpp"
#include "uwb/localizer_node/shard_handover.hpp"
#include "uwb/localizer_node/shard_serving.hpp"
#include "uwb/localizer_node/tag_pose_writers.hpp"
#include "uwb/localizer_node/tag_tf.hpp"

namespace uwb::localizer_node {

// The pipeline's counters, and the node's own: what it does not hand to the pipeline.
struct Stats : localization::TagPipelineStats {
  uint64_t ignored_ranges = 0;  // anchor-anchor ranges on /uwb/ranges (not ours)
  uint64_t not_served = 0;      // tag updates of another shard's tags (sharded: left to it)
};

// Converts messages for a localization::TagPipeline, which holds the map in use and decides
// everything per tag update, publishes its fixes and logs its outcomes.
class LocalizerNode {
 public:
  // `shard`: this process's share of the tags when localizer.shards > 1 (0..shards-1).
  LocalizerNode(dds::Participant& participant, const config::Deployment& deployment, int shard = 0);
  ~LocalizerNode();
  LocalizerNode(const LocalizerNode&) = delete;
  LocalizerNode& operator=(const LocalizerNode&) = delete;

  Stats stats() const;

 private:
  void on_map(const uwb_msgs::msg::AnchorMap& msg, bool propagated);
  void on_ranges(const uwb_msgs::msg::RangeArray& msg);
  void on_tag_update(const localization::TagUpdate& update, const builtin_interfaces::msg::Time& stamp, double now_s);
  void publish_fix(uint16_t tag, const builtin_interfaces::msg::Time& stamp, const localization::Fix& fix,
                   uint32_t calibration_id);
  std::vector<dds::Diagnostic> diagnostics();  // on the diagnostics publisher's thread
  // Sharded: the range reader's filter and the log follow the shards alive.
  void on_shards_alive(dds::ShardMask alive);
  bool serves(uint16_t tag, double stamp_s) { return shards_ == 1 || handover_.serves(tag, stamp_s); }

  dds::Participant& participant_;
  const std::string network_;
  const int shard_;
  const int shards_;
  std::atomic<dds::ShardMask> shards_alive_;
  ShardHandover handover_;  // sharded: which updates are ours (ShardServing keeps it current)

  // Maps arrive on the map readers' threads, ranges on the range reader's: one mutex around the
  // pipeline (held for one update's solve, not while publishing).
  mutable std::mutex mutex_;  // guards pipeline_, ignored_ranges_, not_served_, sharding_
  localization::TagPipeline pipeline_;
  uint64_t ignored_ranges_ = 0;
  uint64_t not_served_ = 0;
  // The range reader's own (it calls one handler at a time): the sample's tag updates, their
  // stamps as received, and the last update's result, kept so that their buffers are reused.
  std::vector<localization::TagUpdate> updates_;
  std::vector<builtin_interfaces::msg::Time> stamps_;
  localization::UpdateResult result_;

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
// The pipeline's options: the three above, and the anchor offsets learnt when offset_sigma_m > 0.
localization::TagPipelineOptions pipeline_options(const config::Deployment& deployment);

}  // namespace uwb::localizer_node
