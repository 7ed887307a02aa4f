// Writes a rosbag2 bag in its sqlite3 storage, as rosbag2 does: a folder <name>/ holding
// <name>_0.db3 (tables `topics` and `messages`, index `timestamp_idx`) and metadata.yaml.
// Messages are stored as given: for ROS 2 that is the CDR of the message with its 4-byte
// encapsulation header, exactly what rmw puts on the wire. Not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "uwb/bag/metadata.hpp"

namespace uwb::bag {

class BagWriter {
 public:
  // Creates the folder `bag` (it must not exist yet) and its database. Throws BagError.
  explicit BagWriter(const std::filesystem::path& bag);
  ~BagWriter();  // close(); an error then is dropped
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  // Registers a topic and returns its id; the same name again returns the same id when the type
  // is the same, else throws BagError.
  int64_t add_topic(const TopicMetadata& topic);
  // One message at `timestamp_ns` (nanoseconds since the epoch: when it was received).
  void write(int64_t topic_id, int64_t timestamp_ns, const uint8_t* data, std::size_t size);
  void write(int64_t topic_id, int64_t timestamp_ns, const std::vector<uint8_t>& data) {
    write(topic_id, timestamp_ns, data.data(), data.size());
  }
  // Commits what was written and rewrites metadata.yaml, so the bag on disk is whole as it is now.
  void flush();
  // flush(), then closes the database. Nothing can be written afterwards.
  void close();

  const Metadata& metadata() const;  // counts include what is not flushed yet
  const std::filesystem::path& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uwb::bag
