#include "uwb/bag/bag_reader.hpp"

#include <map>

#include "db_file_check.hpp"
#include "sqlite_db.hpp"
#include "uwb/bag/bag_error.hpp"

namespace uwb::bag {
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kNoTopic = static_cast<std::size_t>(-1);

// One storage file: its database and its topic ids mapped onto the metadata's topics.
struct File {
  std::string name;
  std::unique_ptr<detail::Database> db;
  std::map<int64_t, std::size_t> topic_of_id;  // topics.id -> index into the metadata's topics
};

fs::path normalized(const fs::path& bag) {
  fs::path p = bag.lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p;
}

}  // namespace

struct BagReader::Impl {
  std::string name;
  Metadata metadata;
  std::vector<TopicMetadata> topics;
  std::vector<File> files;
  std::vector<std::size_t> selected;  // empty: all
  std::size_t file = 0;               // the file being read
  std::optional<detail::Statement> query;

  [[noreturn]] void fail(const std::string& what) const { throw BagError(name + ": " + what); }

  std::size_t index_of(const std::string& topic) const {
    for (std::size_t i = 0; i < topics.size(); ++i)
      if (topics[i].name == topic) return i;
    return kNoTopic;
  }

  // Maps the file's topics table onto metadata.yaml's topics. Throws BagError("<file>: ...").
  void read_topics(File& f) {
    detail::Statement s = f.db->prepare("SELECT id, name, type, serialization_format FROM topics");
    while (s.step()) {
      const std::string topic = s.column_text(1);
      const std::size_t i = index_of(topic);
      if (i == kNoTopic) continue;  // not in metadata.yaml: only a problem if it has messages (check_counts)
      if (s.column_text(2) != topics[i].type)
        throw BagError(f.name + ": topic " + topic + " has type " + s.column_text(2) + ", metadata.yaml says " +
                       topics[i].type);
      f.topic_of_id[s.column_int64(0)] = i;
    }
  }

  void open_files(const fs::path& bag) {
    if (metadata.storage_identifier != "sqlite3")
      fail("storage '" + metadata.storage_identifier + "': only rosbag2's sqlite3 storage is read");
    if (!metadata.compression_format.empty())
      fail("compressed (" + metadata.compression_format + "): only uncompressed bags are read");
    for (const std::string& rel : metadata.relative_file_paths) {
      const fs::path path = bag / fs::path(rel).filename();  // rosbag2 wrote paths with the folder in Foxy
      File f{path.filename().string(), nullptr, {}};
      try {
        detail::check_db_file(path);
        f.db = std::make_unique<detail::Database>(path.string(), detail::Database::Mode::ReadOnly);
        read_topics(f);
      } catch (const BagError& e) {
        fail(e.what());
      }
      files.push_back(std::move(f));
    }
  }

  std::string message_sql(const File& f) const {
    std::string sql = "SELECT topic_id, timestamp, data FROM messages";
    if (!selected.empty()) {
      std::string ids;
      for (const auto& [id, topic] : f.topic_of_id)
        for (std::size_t s : selected)
          if (s == topic) ids += (ids.empty() ? "" : ",") + std::to_string(id);
      sql += " WHERE topic_id IN (" + ids + ")";
    }
    return sql + " ORDER BY timestamp, id";
  }

  // Runs `body` on the file's database; sqlite's errors become "<bag>: <file>: ... (the file is
  // truncated or damaged)".
  template <typename Body>
  auto guarded(Body body) {
    try {
      return body();
    } catch (const BagError& e) {
      query.reset();
      fail(std::string(e.what()) + " (the file is truncated or damaged)");
    }
  }

  bool next(BagMessage& out) {
    while (file < files.size()) {
      File& f = files[file];
      const bool row = guarded([&] {
        if (!query) query.emplace(f.db->prepare(message_sql(f)));
        return query->step();
      });
      if (row) {
        const int64_t id = query->column_int64(0);
        const auto it = f.topic_of_id.find(id);
        if (it == f.topic_of_id.end())
          fail(f.name + ": a message of topic id " + std::to_string(id) + ", which metadata.yaml does not list");
        out.topic = it->second;
        out.timestamp_ns = query->column_int64(1);
        out.data = query->column_blob(2);
        return true;
      }
      query.reset();
      ++file;
    }
    return false;
  }

  // (topic id, messages) of one file.
  std::vector<std::pair<int64_t, uint64_t>> counts_of(File& f) {
    return guarded([&] {
      std::vector<std::pair<int64_t, uint64_t>> counts;
      detail::Statement s = f.db->prepare("SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id");
      while (s.step()) counts.emplace_back(s.column_int64(0), static_cast<uint64_t>(s.column_int64(1)));
      return counts;
    });
  }
};

BagReader::BagReader(const fs::path& bag) : impl_(std::make_unique<Impl>()) {
  const fs::path path = normalized(bag);
  impl_->name = path.filename().string();
  impl_->metadata = read_metadata(path);
  for (const TopicInformation& t : impl_->metadata.topics) impl_->topics.push_back(t.topic);
  impl_->open_files(path);
}

BagReader::~BagReader() = default;

const Metadata& BagReader::metadata() const { return impl_->metadata; }
const std::vector<TopicMetadata>& BagReader::topics() const { return impl_->topics; }
const std::string& BagReader::name() const { return impl_->name; }

std::optional<std::size_t> BagReader::find_topic(const std::string& name) const {
  const std::size_t i = impl_->index_of(name);
  if (i == kNoTopic) return std::nullopt;
  return i;
}

void BagReader::select(const std::vector<std::size_t>& topics) {
  for (std::size_t t : topics)
    if (t >= impl_->topics.size()) impl_->fail("no topic number " + std::to_string(t));
  impl_->selected = topics;
  rewind();
}

bool BagReader::next(BagMessage& out) { return impl_->next(out); }

void BagReader::rewind() {
  impl_->query.reset();
  impl_->file = 0;
}

std::vector<uint64_t> BagReader::count_messages() {
  std::vector<uint64_t> counts(impl_->topics.size(), 0);
  for (File& f : impl_->files) {
    for (const auto& [id, n] : impl_->counts_of(f)) {
      const auto it = f.topic_of_id.find(id);
      if (it == f.topic_of_id.end())
        impl_->fail(f.name + ": " + std::to_string(n) + " messages of topic id " + std::to_string(id) +
                    ", which metadata.yaml does not list");
      counts[it->second] += n;
    }
  }
  return counts;
}

void BagReader::check_counts() {
  const std::vector<uint64_t> counts = count_messages();
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const uint64_t listed = impl_->metadata.topics[i].message_count;
    if (counts[i] != listed)
      impl_->fail("topic " + impl_->topics[i].name + ": " + std::to_string(counts[i]) + " messages in the files, " +
                  std::to_string(listed) + " in metadata.yaml: the bag is truncated or damaged");
  }
}

}  // namespace uwb::bag
