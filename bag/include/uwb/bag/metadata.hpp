// metadata.yaml of a rosbag2 bag (the `rosbag2_bagfile_information` map). Reads versions 1 to 9
// (what rosbag2 from Foxy to Jazzy writes; fields of later versions are ignored) and writes
// version 5, Humble's, which every later rosbag2 reads.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace uwb::bag {

struct TopicMetadata {
  std::string name;                        // "/uwb/ranges"
  std::string type;                        // ROS 2's: "uwb_msgs/msg/RangeArray"
  std::string serialization_format = "cdr";
  std::string offered_qos_profiles;        // qos_profile.hpp
};

struct TopicInformation {
  TopicMetadata topic;
  uint64_t message_count = 0;
};

struct FileInformation {
  std::string path;  // relative to the bag's folder
  int64_t starting_time_ns = 0;
  int64_t duration_ns = 0;
  uint64_t message_count = 0;
};

struct Metadata {
  int version = 5;
  std::string storage_identifier = "sqlite3";
  std::vector<std::string> relative_file_paths;
  int64_t duration_ns = 0;
  int64_t starting_time_ns = 0;  // nanoseconds since the epoch
  uint64_t message_count = 0;
  std::vector<TopicInformation> topics;
  std::string compression_format;
  std::string compression_mode;
  std::vector<FileInformation> files;  // version >= 5
};

// The metadata.yaml version write_metadata() emits: Humble's, which every later rosbag2 reads.
inline constexpr int kWrittenMetadataVersion = 5;

// Parses the text of a metadata.yaml; `origin` names it in errors. Throws BagError
// ("<origin>: topics_with_message_count[3].topic_metadata.type: missing").
Metadata parse_metadata(const std::string& yaml, const std::string& origin);
// The text rosbag2 writes for `m` (as version 5).
std::string emit_metadata(const Metadata& m);

// <bag>/metadata.yaml; throws BagError naming the bag.
Metadata read_metadata(const std::filesystem::path& bag);
// Writes <bag>/metadata.yaml atomically (a temporary file renamed over it).
void write_metadata(const std::filesystem::path& bag, const Metadata& m);

}  // namespace uwb::bag
