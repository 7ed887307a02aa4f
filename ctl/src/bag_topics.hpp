// The topics `uwb_ctl record` subscribes (by default all of them): ranges, commands, status, maps,
// fixes, with the contract's ROS 2 types and the QoS profiles of their writers and of our reader.
#pragma once

#include <string>
#include <vector>

#include "uwb/dds/topics.hpp"

namespace uwb::ctl {

struct BagTopic {
  const char* short_name;  // "ranges", as `uwb_ctl echo` names it
  dds::TopicSpec writer;   // ROS 2 name and the writer's profile: what the topic offers
  dds::TopicSpec reader;   // the recorder's reader profile
  const char* ros_type;    // "uwb_msgs/msg/RangeArray"
};

const std::vector<BagTopic>& bag_topics();
// By ROS 2 name ("/uwb/ranges") or short name ("ranges"); nullptr when it is neither.
const BagTopic* find_bag_topic(const std::string& name);
// "/uwb/ranges (ranges), /uwb/calibration/command (commands), ..." for error messages.
std::string bag_topic_names();

}  // namespace uwb::ctl
