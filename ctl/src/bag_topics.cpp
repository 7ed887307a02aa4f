#include "bag_topics.hpp"

namespace uwb::ctl {

const std::vector<BagTopic>& bag_topics() {
  static const std::vector<BagTopic> topics = {
      {"ranges", dds::kRanges, dds::kRanges, "uwb_msgs/msg/RangeArray"},
      {"commands", dds::kCalibrationCommand, dds::kCalibrationCommand, "uwb_msgs/msg/CalibrationCommand"},
      // Every status transition, not only the latest (the log reader keeps the last 100).
      {"status", dds::kCalibrationStatus, dds::kCalibrationStatusLog, "uwb_msgs/msg/CalibrationStatus"},
      {"anchors", dds::kAnchors, dds::kAnchors, "uwb_msgs/msg/AnchorMap"},
      {"propagated", dds::kAnchorsPropagated, dds::kAnchorsPropagated, "uwb_msgs/msg/AnchorMap"},
      {"tags", dds::kTags, dds::kTags, "uwb_msgs/msg/TagFix"},
  };
  return topics;
}

const BagTopic* find_bag_topic(const std::string& name) {
  for (const BagTopic& t : bag_topics())
    if (name == t.writer.ros_name || name == t.short_name) return &t;
  return nullptr;
}

std::string bag_topic_names() {
  std::string names;
  for (const BagTopic& t : bag_topics())
    names += (names.empty() ? "" : ", ") + std::string(t.writer.ros_name) + " (" + t.short_name + ")";
  return names;
}

}  // namespace uwb::ctl
