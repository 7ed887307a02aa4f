// Reads a rosbag2 bag in its sqlite3 storage: metadata.yaml, then the messages of every file it
// lists, in time order. Bags written by rosbag2 (Foxy .. Jazzy, uncompressed) and by BagWriter.
// A file that is cut short, a topic the files and metadata.yaml disagree on, or anything sqlite
// cannot read throws BagError with one line naming the bag, the file and, where known, the topic.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uwb/bag/metadata.hpp"

namespace uwb::bag {

struct BagMessage {
  std::size_t topic = 0;      // index into BagReader::topics()
  int64_t timestamp_ns = 0;   // when the recorder received it, nanoseconds since the epoch
  std::vector<uint8_t> data;  // the serialized message (CDR with its encapsulation header)
};

class BagReader {
 public:
  // Reads metadata.yaml and opens every file read-only, checking each file's length against its
  // SQLite header and its topics table against metadata.yaml. Throws BagError.
  explicit BagReader(const std::filesystem::path& bag);
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  const Metadata& metadata() const;
  // The topics of metadata.yaml, in its order.
  const std::vector<TopicMetadata>& topics() const;
  std::optional<std::size_t> find_topic(const std::string& name) const;
  // The name the errors use for this bag (its folder's name).
  const std::string& name() const;

  // From now on only these topics (indices into topics()); empty: all. Starts over.
  void select(const std::vector<std::size_t>& topics);
  // The next message in time order; false after the last. Throws BagError.
  bool next(BagMessage& out);
  // Back to the first message.
  void rewind();

  // Messages per topic (index into topics()) that the files hold.
  std::vector<uint64_t> count_messages();
  // Throws BagError when count_messages() and metadata.yaml disagree on a topic
  // ("run1: topic /uwb/ranges: 120 messages in run1_0.db3, 150 in metadata.yaml: ...").
  void check_counts();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uwb::bag
