// Shared by the bag tests: a small bag of made-up messages, the rows of a bag's files read with
// sqlite3 directly (not through the reader under test), and the maps `uwb_ctl recalibrate` prints.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "uwb/bag/bag_writer.hpp"
#include "uwb/bag/qos_profile.hpp"

namespace uwb::test {

struct MadeUpMessage {
  int64_t topic_id;
  int64_t timestamp_ns;
  std::vector<uint8_t> data;
};

// `n` messages over three topics, 20..400 bytes each, timestamps 1 ms apart but written out of
// order now and then (a recorder's threads do that).
inline std::vector<MadeUpMessage> write_made_up_bag(const std::filesystem::path& bag, int n, uint32_t seed = 5) {
  bag::BagWriter w(bag);
  const std::string qos = bag::offered_qos_profiles_yaml({bag::QosProfile{}});
  w.add_topic({"/a", "pkg/msg/A", "cdr", qos});
  w.add_topic({"/b/c", "pkg/msg/B", "cdr", qos});
  w.add_topic({"/d", "pkg/msg/A", "cdr", ""});
  std::mt19937 rng(seed);
  std::vector<MadeUpMessage> written;
  for (int i = 0; i < n; ++i) {
    MadeUpMessage m{1 + static_cast<int64_t>(rng() % 3), 1'700'000'000'000'000'000 + 1'000'000LL * (i ^ (i % 7 == 3)),
                    std::vector<uint8_t>(20 + rng() % 380)};
    for (auto& b : m.data) b = static_cast<uint8_t>(rng());
    w.write(m.topic_id, m.timestamp_ns, m.data);
    written.push_back(m);
    if (i % 50 == 49) w.flush();
  }
  w.close();
  return written;
}

// Every row of `sql` as text columns, read with sqlite3 itself.
inline std::vector<std::vector<std::string>> sqlite_rows(const std::filesystem::path& db_file, const std::string& sql) {
  sqlite3* db = nullptr;
  std::vector<std::vector<std::string>> rows;
  if (sqlite3_open_v2(db_file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return rows;
  }
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) == SQLITE_OK) {
    while (sqlite3_step(stmt) == SQLITE_ROW) {
      std::vector<std::string> row;
      for (int c = 0; c < sqlite3_column_count(stmt); ++c) {
        const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(stmt, c));
        row.emplace_back(t == nullptr ? "" : t);
      }
      rows.push_back(row);
    }
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return rows;
}

// The map tables of recalibrate's output: per map, rows "id x y z sx sy sz".
inline std::vector<std::vector<std::vector<double>>> printed_maps(const std::string& out) {
  std::vector<std::vector<std::vector<double>>> maps;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("round ", 0) == 0 && line.find(": map ") != std::string::npos) maps.emplace_back();
    std::istringstream ls(line);
    std::vector<double> v;
    for (double x; ls >> x;) v.push_back(x);
    if (v.size() == 7 && ls.eof() && !maps.empty()) maps.back().push_back(v);
  }
  return maps;
}

}  // namespace uwb::test
