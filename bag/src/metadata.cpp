#include "uwb/bag/metadata.hpp"

#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "uwb/bag/bag_error.hpp"

namespace uwb::bag {
namespace {

// A required key of `node`, or BagError naming its path.
YAML::Node need(const YAML::Node& node, const std::string& key, const std::string& path) {
  if (!node.IsMap()) throw BagError(path + ": not a map");
  const YAML::Node v = node[key];
  if (!v) throw BagError(path + "." + key + ": missing");
  return v;
}

template <typename T>
T need_as(const YAML::Node& node, const std::string& key, const std::string& path) {
  const YAML::Node v = need(node, key, path);
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    throw BagError(path + "." + key + ": not a valid value");
  }
}

int64_t nanoseconds(const YAML::Node& node, const std::string& key, const char* field, const std::string& path) {
  const YAML::Node v = need(node, key, path);
  return need_as<int64_t>(v, field, path + "." + key);
}

TopicInformation topic_of(const YAML::Node& n, int version, const std::string& path) {
  TopicInformation t;
  const YAML::Node m = need(n, "topic_metadata", path);
  const std::string mp = path + ".topic_metadata";
  t.topic.name = need_as<std::string>(m, "name", mp);
  t.topic.type = need_as<std::string>(m, "type", mp);
  t.topic.serialization_format = need_as<std::string>(m, "serialization_format", mp);
  if (version >= 4) t.topic.offered_qos_profiles = need_as<std::string>(m, "offered_qos_profiles", mp);
  t.message_count = need_as<uint64_t>(n, "message_count", path);
  return t;
}

FileInformation file_of(const YAML::Node& n, const std::string& path) {
  FileInformation f;
  f.path = need_as<std::string>(n, "path", path);
  f.starting_time_ns = nanoseconds(n, "starting_time", "nanoseconds_since_epoch", path);
  f.duration_ns = nanoseconds(n, "duration", "nanoseconds", path);
  f.message_count = need_as<uint64_t>(n, "message_count", path);
  return f;
}

YAML::Node sequence(const YAML::Node& node, const std::string& key, const std::string& path) {
  const YAML::Node v = need(node, key, path);
  if (!v.IsSequence()) throw BagError(path + "." + key + ": not a list");
  return v;
}

Metadata metadata_of(const YAML::Node& root) {
  const std::string p = "rosbag2_bagfile_information";
  const YAML::Node info = need(root, p, "metadata");
  Metadata m;
  m.version = need_as<int>(info, "version", p);
  if (m.version < 1 || m.version > 9) throw BagError(p + ".version: " + std::to_string(m.version) + " is not 1..9");
  m.storage_identifier = need_as<std::string>(info, "storage_identifier", p);
  m.duration_ns = nanoseconds(info, "duration", "nanoseconds", p);
  m.starting_time_ns = nanoseconds(info, "starting_time", "nanoseconds_since_epoch", p);
  m.message_count = need_as<uint64_t>(info, "message_count", p);
  for (const YAML::Node& f : sequence(info, "relative_file_paths", p)) m.relative_file_paths.push_back(f.as<std::string>());
  const YAML::Node topics = sequence(info, "topics_with_message_count", p);
  for (std::size_t i = 0; i < topics.size(); ++i)
    m.topics.push_back(topic_of(topics[i], m.version, p + ".topics_with_message_count[" + std::to_string(i) + "]"));
  if (m.version >= 3) {
    m.compression_format = need_as<std::string>(info, "compression_format", p);
    m.compression_mode = need_as<std::string>(info, "compression_mode", p);
  }
  if (m.version >= 5) {
    const YAML::Node files = sequence(info, "files", p);
    for (std::size_t i = 0; i < files.size(); ++i) m.files.push_back(file_of(files[i], p + ".files[" + std::to_string(i) + "]"));
  }
  return m;
}

YAML::Node ns_node(const char* field, int64_t value) {
  YAML::Node n;
  n[field] = value;
  return n;
}

}  // namespace

Metadata parse_metadata(const std::string& yaml, const std::string& origin) {
  try {
    return metadata_of(YAML::Load(yaml));
  } catch (const BagError& e) {
    throw BagError(origin + ": " + e.what());
  } catch (const YAML::Exception& e) {
    throw BagError(origin + ": not valid YAML: " + e.msg);
  }
}

std::string emit_metadata(const Metadata& m) {
  YAML::Node info;
  info["version"] = kWrittenMetadataVersion;
  info["storage_identifier"] = m.storage_identifier;
  info["duration"] = ns_node("nanoseconds", m.duration_ns);
  info["starting_time"] = ns_node("nanoseconds_since_epoch", m.starting_time_ns);
  info["message_count"] = m.message_count;
  info["topics_with_message_count"] = YAML::Node(YAML::NodeType::Sequence);
  for (const TopicInformation& t : m.topics) {
    YAML::Node meta;
    meta["name"] = t.topic.name;
    meta["type"] = t.topic.type;
    meta["serialization_format"] = t.topic.serialization_format;
    meta["offered_qos_profiles"] = t.topic.offered_qos_profiles;
    YAML::Node n;
    n["topic_metadata"] = meta;
    n["message_count"] = t.message_count;
    info["topics_with_message_count"].push_back(n);
  }
  info["compression_format"] = m.compression_format;
  info["compression_mode"] = m.compression_mode;
  info["relative_file_paths"] = YAML::Node(YAML::NodeType::Sequence);
  for (const std::string& f : m.relative_file_paths) info["relative_file_paths"].push_back(f);
  info["files"] = YAML::Node(YAML::NodeType::Sequence);
  for (const FileInformation& f : m.files) {
    YAML::Node n;
    n["path"] = f.path;
    n["starting_time"] = ns_node("nanoseconds_since_epoch", f.starting_time_ns);
    n["duration"] = ns_node("nanoseconds", f.duration_ns);
    n["message_count"] = f.message_count;
    info["files"].push_back(n);
  }
  YAML::Node root;
  root["rosbag2_bagfile_information"] = info;
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

Metadata read_metadata(const std::filesystem::path& bag) {
  const std::filesystem::path file = bag / "metadata.yaml";
  const std::string origin = bag.filename().string() + "/metadata.yaml";
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    if (!std::filesystem::is_directory(bag)) throw BagError(bag.string() + ": no such bag (a rosbag2 bag is a folder)");
    throw BagError(origin + ": missing (was the recording interrupted?)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_metadata(text.str(), origin);
}

void write_metadata(const std::filesystem::path& bag, const Metadata& m) {
  const std::filesystem::path file = bag / "metadata.yaml";
  const std::filesystem::path tmp = bag / ".metadata.yaml.tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << emit_metadata(m);
    if (!out.flush()) throw BagError(bag.filename().string() + ": cannot write metadata.yaml");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw BagError(bag.filename().string() + ": cannot write metadata.yaml: " + ec.message());
}

}  // namespace uwb::bag
