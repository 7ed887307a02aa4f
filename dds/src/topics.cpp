#include "uwb/dds/topics.hpp"

#include <cstdio>

namespace uwb::dds {

std::string wire_topic_name(const std::string& ros_name) {
  return ros_name.empty() || ros_name[0] != '/' ? "rt/" + ros_name : "rt" + ros_name;
}

std::string tag_pose_topic(uint16_t tag) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "/uwb/tags/tag_%04x/pose", tag);
  return buf;
}

}  // namespace uwb::dds
