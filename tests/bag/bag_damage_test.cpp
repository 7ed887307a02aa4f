// Damaged bags: a file cut at any byte, a cut metadata.yaml, files and metadata that disagree.
// The reader must say so in one line (BagError) and never crash or read a cut bag as whole.
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "bag_test_util.hpp"
#include "process.hpp"
#include "uwb/bag/bag_error.hpp"
#include "uwb/bag/bag_reader.hpp"

namespace {
namespace fs = std::filesystem;
namespace bag = uwb::bag;

// Opens, counts and reads everything; the error, or "" when the bag read whole.
std::string read_all(const fs::path& b) {
  try {
    bag::BagReader reader(b);
    reader.check_counts();
    bag::BagMessage m;
    while (reader.next(m)) {
    }
  } catch (const bag::BagError& e) {
    return e.what();
  }
  return "";
}

void cut(const fs::path& file, uintmax_t size) { fs::resize_file(file, size); }

std::string file_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(BagDamage, AFileCutAtAnyByteIsAnError) {
  uwb::test::TempDir dir("bag");
  uwb::test::write_made_up_bag(dir.file("whole"), 400);
  const uintmax_t size = fs::file_size(dir.file("whole/whole_0.db3"));
  ASSERT_GT(size, 20 * 4096u);
  ASSERT_EQ(read_all(dir.file("whole")), "");
  std::mt19937 rng(20);
  std::vector<uintmax_t> cuts = {0, 1, 99, 100, 4096, 8192, size - 4096, size - 1};
  for (int i = 0; i < 40; ++i) cuts.push_back(rng() % size);
  for (std::size_t i = 0; i < cuts.size(); ++i) {
    const std::string name = "cut" + std::to_string(i);
    fs::create_directory(dir.file(name));
    fs::copy_file(dir.file("whole/whole_0.db3"), dir.file(name + "/whole_0.db3"));
    fs::copy_file(dir.file("whole/metadata.yaml"), dir.file(name + "/metadata.yaml"));
    cut(dir.file(name + "/whole_0.db3"), cuts[i]);
    const std::string error = read_all(dir.file(name));
    EXPECT_NE(error, "") << "cut at " << cuts[i] << " of " << size << " read as a whole bag";
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_EQ(error.rfind(name + ": whole_0.db3: ", 0), 0u) << error;
    fs::remove_all(dir.file(name));
  }
}

TEST(BagDamage, ACutMetadataIsAnErrorOrUnchanged) {
  uwb::test::TempDir dir("bag");
  uwb::test::write_made_up_bag(dir.file("whole"), 100);
  const std::string text = file_text(dir.file("whole/metadata.yaml"));
  const bag::Metadata whole = bag::read_metadata(dir.file("whole"));
  for (std::size_t at = 0; at < text.size(); at += 7) {
    {
      std::ofstream out(dir.file("whole/metadata.yaml"), std::ios::binary | std::ios::trunc);
      out << text.substr(0, at);
    }
    const std::string error = read_all(dir.file("whole"));
    if (error.empty())  // a cut in trailing text only
      EXPECT_EQ(bag::emit_metadata(bag::read_metadata(dir.file("whole"))), bag::emit_metadata(whole)) << at;
    else
      EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
}

TEST(BagDamage, FilesAndMetadataThatDisagree) {
  uwb::test::TempDir dir("bag");
  uwb::test::write_made_up_bag(dir.file("b"), 60);
  const std::string text = file_text(dir.file("b/metadata.yaml"));
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    std::ofstream(dir.file("b/metadata.yaml"), std::ios::binary | std::ios::trunc) << t;
    return read_all(dir.file("b"));
  };
  EXPECT_NE(with("type: pkg/msg/B", "type: pkg/msg/C"), "");
  EXPECT_EQ(with("type: pkg/msg/B", "type: pkg/msg/C"),
            "b: b_0.db3: topic /b/c has type pkg/msg/B, metadata.yaml says pkg/msg/C");
  EXPECT_NE(with("name: /b/c", "name: /x").find("messages of topic id 2, which metadata.yaml does not list"),
            std::string::npos);
  EXPECT_NE(with("b_0.db3\n", "b_1.db3\n").find("b: b_1.db3: missing"), std::string::npos);
  EXPECT_NE(with("storage_identifier: sqlite3", "storage_identifier: mcap").find("only rosbag2's sqlite3 storage"),
            std::string::npos);
  EXPECT_NE(with("compression_format: \"\"", "compression_format: zstd").find("only uncompressed bags"),
            std::string::npos);
  // One message fewer in the files than metadata.yaml counts (as a bag cut at a page boundary).
  std::ofstream(dir.file("b/metadata.yaml"), std::ios::binary | std::ios::trunc) << text;
  const auto rows = uwb::test::sqlite_rows(dir.file("b/b_0.db3"), "SELECT COUNT(*) FROM messages WHERE topic_id = 1");
  const std::string count = rows.at(0).at(0);
  std::string t = text;
  const std::string key = "message_count: " + count + "\n";
  const std::size_t at = t.find(key, t.find("name: /a"));
  ASSERT_NE(at, std::string::npos);
  t.replace(at, key.size(), "message_count: " + std::to_string(std::stoi(count) + 1) + "\n");
  std::ofstream(dir.file("b/metadata.yaml"), std::ios::binary | std::ios::trunc) << t;
  EXPECT_EQ(read_all(dir.file("b")), "b: topic /a: " + count + " messages in the files, " +
                                         std::to_string(std::stoi(count) + 1) +
                                         " in metadata.yaml: the bag is truncated or damaged");
}

}  // namespace
