// libFuzzer target: uwb::bag's reader on damaged bags. A small, whole bag is written once; each
// input then damages a copy of it and reads it all (metadata.yaml, every file, the counts, every
// message, every topic's QoS text). The first byte picks the damage:
//   0: the .db3 cut at the offset of bytes 1..4 (must be refused: a cut bag never reads whole);
//   1: metadata.yaml replaced by the rest of the input (YAML of any shape);
//   2: bytes of the .db3 changed: (offset u32, xor u8) pairs from the rest of the input.
// Only BagError may come out; anything else (another exception, a crash, a hang) is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "uwb/bag/bag_error.hpp"
#include "uwb/bag/bag_reader.hpp"
#include "uwb/bag/bag_writer.hpp"
#include "uwb/bag/qos_profile.hpp"

namespace fs = std::filesystem;

namespace {

struct Template {
  fs::path work;
  std::string db;        // the whole template_0.db3
  std::string metadata;  // its metadata.yaml
};

// Memory rather than disk when there is /dev/shm: a run writes a file or two.
fs::path work_root() {
  std::error_code ec;
  return fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
}

fs::path work_dir() { return work_root() / ("uwb_fuzz_bag_" + std::to_string(::getpid())); }

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void spit(const fs::path& file, const char* data, std::size_t size) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
}

// Two topics, 40 messages of 8..47 bytes, fixed times: the same bytes every run (small, since
// yaml-cpp and sqlite under ASan make a whole read cost about a millisecond).
const Template& the_template() {
  static const Template t = [] {
    Template t;
    t.work = work_dir();
    fs::remove_all(t.work);
    fs::create_directories(t.work);
    std::atexit([] { fs::remove_all(work_dir()); });
    {
      uwb::bag::BagWriter w(t.work / "template");
      uwb::bag::QosProfile latched;
      latched.depth = 1;
      latched.durability = uwb::bag::Durability::TransientLocal;
      w.add_topic({"/uwb/anchors", "uwb_msgs/msg/AnchorMap", "cdr", uwb::bag::offered_qos_profiles_yaml({latched})});
      w.add_topic({"/x", "pkg/msg/X", "cdr", ""});
      for (int i = 0; i < 40; ++i)
        w.write(1 + i % 2, 1'700'000'000'000'000'000 + 1'000'000LL * i,
                std::vector<uint8_t>(static_cast<std::size_t>(8 + i), static_cast<uint8_t>(i)));
    }
    t.db = slurp(t.work / "template" / "template_0.db3");
    t.metadata = slurp(t.work / "template" / "metadata.yaml");
    fs::create_directories(t.work / "b");
    spit(t.work / "b" / "template_0.db3", t.db.data(), t.db.size());
    spit(t.work / "b" / "metadata.yaml", t.metadata.data(), t.metadata.size());
    return t;
  }();
  return t;
}

uint32_t u32(const uint8_t* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<uint32_t>(p[3]) << 24); }

// Reads everything; true when the bag read whole.
bool read_all(const fs::path& bag) {
  try {
    uwb::bag::BagReader reader(bag);
    reader.check_counts();
    for (const auto& t : reader.topics()) uwb::bag::parse_offered_qos_profiles(t.offered_qos_profiles, t.name);
    uwb::bag::BagMessage m;
    for (int n = 0; reader.next(m); ++n) UWB_FUZZ_CHECK(n < 1'000'000);
    return true;
  } catch (const uwb::bag::BagError&) {
    return false;
  }
}

// Writes `text` to `file` unless it holds it already (the last run's content is remembered).
void put(const fs::path& file, const std::string& text, std::string& on_disk) {
  if (text == on_disk) return;
  spit(file, text.data(), text.size());
  on_disk = text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const Template& t = the_template();
  static std::string db_on_disk = t.db, metadata_on_disk = t.metadata;
  // Bags are named by their folder; the files keep the template's names in metadata.yaml.
  const fs::path bag = t.work / "b";
  std::string db = t.db;
  std::string metadata = t.metadata;
  const uint8_t mode = data[0] % 3;
  if (mode == 0 && size >= 5) {
    db.resize(u32(data + 1) % db.size());
  } else if (mode == 1) {
    metadata.assign(reinterpret_cast<const char*>(data + 1), size - 1);
  } else if (mode == 2) {
    for (std::size_t i = 1; i + 5 <= size; i += 5) db[u32(data + i) % db.size()] ^= static_cast<char>(data[i + 4]);
  }
  put(bag / "template_0.db3", db, db_on_disk);
  put(bag / "metadata.yaml", metadata, metadata_on_disk);
  const bool whole = read_all(bag);
  if (mode == 0 && size >= 5) UWB_FUZZ_CHECK(!whole);  // a cut file is never read as a whole bag
  return 0;
}
