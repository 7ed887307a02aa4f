// Each tag's pose (/uwb/tag_<id>/pose, geometry_msgs/PoseWithCovarianceStamped), one writer per tag.
//
// Tags are known only once they range, and the fixes are made on Fast DDS's receive thread (the
// range reader delivers in the listener), where no DDS entity may be created: Fast DDS 2.9 stops
// there for good. So a tag's writer is made on a thread of this class's own; after that,
// publish() writes at once on the caller's thread. The topics are volatile: a pose is written
// only while some reader is matched, so the poses before the writer exists are left out, as a
// writer made just then would leave them out too.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <unordered_map>

#include <geometry_msgs/msg/PoseWithCovarianceStampedPubSubTypes.h>

#include "uwb/dds/participant.hpp"
#include "uwb/dds/writer.hpp"

namespace uwb::localizer_node {

class TagPoseWriters {
 public:
  using Pose = geometry_msgs::msg::PoseWithCovarianceStamped;

  explicit TagPoseWriters(dds::Participant& participant);
  ~TagPoseWriters();
  TagPoseWriters(const TagPoseWriters&) = delete;
  TagPoseWriters& operator=(const TagPoseWriters&) = delete;

  // Never blocks on DDS entity creation; any thread.
  void publish(uint16_t tag, const Pose& pose);

 private:
  using PoseWriter = dds::Writer<geometry_msgs::msg::PoseWithCovarianceStampedPubSubType>;
  void run();

  dds::Participant& participant_;
  std::mutex mutex_;  // guards writers_ (entries are never removed: their pointers stay valid), wanted_
  std::condition_variable wake_;
  std::unordered_map<uint16_t, std::unique_ptr<PoseWriter>> writers_;
  std::set<uint16_t> wanted_;  // tags whose writer is not made yet
  bool stopping_ = false;
  std::thread thread_;  // last: starts when the rest exists
};

}  // namespace uwb::localizer_node
