#include "uwb/bag/bag_writer.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include "sqlite_db.hpp"
#include "uwb/bag/bag_error.hpp"

namespace uwb::bag {
namespace fs = std::filesystem;

namespace {

// The schema rosbag2's sqlite3 storage writes (the TIERS bag's, Humble), statement for statement.
constexpr const char* kSchema[] = {
    "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
    "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL)",
    "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL, "
    "data BLOB NOT NULL)",
    "CREATE INDEX timestamp_idx ON messages (timestamp ASC)",
};

fs::path normalized(const fs::path& bag) {
  fs::path p = bag.lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p;
}

fs::path create_folder(const fs::path& bag) {
  if (bag.empty() || bag.filename() == "." || bag.filename() == "..")
    throw BagError("'" + bag.string() + "' cannot name a bag folder");
  std::error_code ec;
  if (fs::exists(bag, ec)) throw BagError(bag.string() + ": already exists (a bag is a new folder)");
  if (!fs::create_directories(bag, ec) || ec)
    throw BagError(bag.string() + ": cannot create the folder: " + ec.message());
  return bag;
}

}  // namespace

struct BagWriter::Impl {
  explicit Impl(const fs::path& bag_path)
      : bag(create_folder(normalized(bag_path))),
        file(bag.filename().string() + "_0.db3"),
        db(std::make_unique<detail::Database>((bag / file).string(), detail::Database::Mode::Create)) {
    db->exec("PRAGMA synchronous = NORMAL");
    for (const char* sql : kSchema) db->exec(sql);
    insert_topic.emplace(db->prepare("INSERT INTO topics (id, name, type, serialization_format, offered_qos_profiles) "
                                    "VALUES (?, ?, ?, ?, ?)"));
    insert_message.emplace(db->prepare("INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)"));
    metadata.relative_file_paths = {file};
    metadata.files = {FileInformation{file, 0, 0, 0}};
    begin();
  }

  void begin() {
    db->exec("BEGIN");
    in_transaction = true;
  }

  void commit() {
    if (!in_transaction) return;
    db->exec("COMMIT");
    in_transaction = false;
  }

  void update_times(int64_t t) {
    first = std::min(first, t);
    last = std::max(last, t);
    metadata.starting_time_ns = first;
    metadata.duration_ns = last - first;
    metadata.files[0].starting_time_ns = first;
    metadata.files[0].duration_ns = last - first;
  }

  fs::path bag;
  std::string file;
  std::unique_ptr<detail::Database> db;
  std::optional<detail::Statement> insert_topic;
  std::optional<detail::Statement> insert_message;
  Metadata metadata;
  std::map<std::string, int64_t> ids;  // topic name -> id (1-based: index + 1 in metadata.topics)
  int64_t first = std::numeric_limits<int64_t>::max();
  int64_t last = std::numeric_limits<int64_t>::min();
  bool in_transaction = false;
  bool closed = false;
};

BagWriter::BagWriter(const fs::path& bag) : impl_(std::make_unique<Impl>(bag)) { flush(); }

BagWriter::~BagWriter() {
  try {
    close();
  } catch (const BagError&) {
    // Nothing sensible to do in a destructor; close() explicitly to see the error.
  }
}

int64_t BagWriter::add_topic(const TopicMetadata& topic) {
  Impl& m = *impl_;
  if (m.closed) throw BagError(m.bag.string() + ": closed");
  if (const auto it = m.ids.find(topic.name); it != m.ids.end()) {
    const TopicMetadata& known = m.metadata.topics[static_cast<std::size_t>(it->second - 1)].topic;
    if (known.type != topic.type)
      throw BagError(m.bag.string() + ": topic " + topic.name + " added as " + known.type + " and as " + topic.type);
    return it->second;
  }
  const int64_t id = static_cast<int64_t>(m.metadata.topics.size()) + 1;
  m.insert_topic->bind(1, id);
  m.insert_topic->bind(2, topic.name);
  m.insert_topic->bind(3, topic.type);
  m.insert_topic->bind(4, topic.serialization_format);
  m.insert_topic->bind(5, topic.offered_qos_profiles);
  m.insert_topic->step();
  m.insert_topic->reset();
  m.metadata.topics.push_back(TopicInformation{topic, 0});
  m.ids[topic.name] = id;
  return id;
}

void BagWriter::write(int64_t topic_id, int64_t timestamp_ns, const uint8_t* data, std::size_t size) {
  Impl& m = *impl_;
  if (m.closed) throw BagError(m.bag.string() + ": closed");
  if (topic_id < 1 || topic_id > static_cast<int64_t>(m.metadata.topics.size()))
    throw BagError(m.bag.string() + ": no topic with id " + std::to_string(topic_id));
  if (!m.in_transaction) m.begin();
  m.insert_message->bind(1, topic_id);
  m.insert_message->bind(2, timestamp_ns);
  m.insert_message->bind_blob(3, data, size);
  m.insert_message->step();
  m.insert_message->reset();
  ++m.metadata.topics[static_cast<std::size_t>(topic_id - 1)].message_count;
  ++m.metadata.message_count;
  m.metadata.files[0].message_count = m.metadata.message_count;
  m.update_times(timestamp_ns);
}

void BagWriter::flush() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.commit();
  write_metadata(m.bag, m.metadata);
}

void BagWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  flush();
  m.closed = true;
  m.insert_topic.reset();
  m.insert_message.reset();
  m.db.reset();
}

const Metadata& BagWriter::metadata() const { return impl_->metadata; }
const fs::path& BagWriter::path() const { return impl_->bag; }

}  // namespace uwb::bag
