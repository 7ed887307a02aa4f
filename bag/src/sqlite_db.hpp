// RAII over the sqlite3 C API: a database and its prepared statements. Every failure throws
// BagError with the file's name and sqlite's message.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace uwb::bag::detail {

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, std::string origin);
  ~Statement();
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void bind(int index, int64_t value);
  void bind(int index, const std::string& text);
  void bind_blob(int index, const uint8_t* data, std::size_t size);
  // Steps once: true when a row is there to read, false when done. Throws on errors.
  bool step();
  void reset();  // ready to run again (bindings kept)

  int64_t column_int64(int column) const;
  std::string column_text(int column) const;
  std::vector<uint8_t> column_blob(int column) const;
  bool column_is_null(int column) const;

 private:
  [[noreturn]] void fail(const std::string& what) const;

  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string origin_;
};

class Database {
 public:
  enum class Mode { ReadOnly, Create };
  // Create: the file must not exist yet.
  Database(const std::string& path, Mode mode);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void exec(const std::string& sql);
  Statement prepare(const std::string& sql);
  const std::string& path() const { return path_; }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace uwb::bag::detail
