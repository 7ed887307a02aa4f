#include "sqlite_db.hpp"

#include <sqlite3.h>

#include <filesystem>

#include "uwb/bag/bag_error.hpp"

namespace uwb::bag::detail {

Statement::Statement(sqlite3* db, const std::string& sql, std::string origin) : db_(db), origin_(std::move(origin)) {
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
    stmt_ = nullptr;
    fail("cannot prepare '" + sql + "'");
  }
}

Statement::~Statement() {
  if (stmt_ != nullptr) sqlite3_finalize(stmt_);
}

Statement::Statement(Statement&& other) noexcept
    : db_(other.db_), stmt_(std::exchange(other.stmt_, nullptr)), origin_(std::move(other.origin_)) {}

void Statement::fail(const std::string& what) const {
  throw BagError(origin_ + ": " + what + ": " + sqlite3_errmsg(db_));
}

void Statement::bind(int index, int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK) fail("cannot bind a value");
}

void Statement::bind(int index, const std::string& text) {
  if (sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    fail("cannot bind a text");
}

void Statement::bind_blob(int index, const uint8_t* data, std::size_t size) {
  // An empty blob must still be a blob, not NULL (messages.data is NOT NULL).
  static const uint8_t empty = 0;
  if (sqlite3_bind_blob64(stmt_, index, size == 0 ? &empty : data, size, SQLITE_STATIC) != SQLITE_OK)
    fail("cannot bind a blob");
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail("cannot read or write");
}

void Statement::reset() { sqlite3_reset(stmt_); }

int64_t Statement::column_int64(int column) const { return sqlite3_column_int64(stmt_, column); }

std::string Statement::column_text(int column) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  return text == nullptr ? std::string() : std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
}

std::vector<uint8_t> Statement::column_blob(int column) const {
  const auto* data = static_cast<const uint8_t*>(sqlite3_column_blob(stmt_, column));
  const int size = sqlite3_column_bytes(stmt_, column);
  if (data == nullptr || size <= 0) return {};
  return std::vector<uint8_t>(data, data + size);
}

bool Statement::column_is_null(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }

Database::Database(const std::string& path, Mode mode) : path_(path) {
  const std::string name = std::filesystem::path(path).filename().string();
  if (mode == Mode::Create && std::filesystem::exists(path)) throw BagError(name + ": already exists");
  const int flags = mode == Mode::ReadOnly ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    const std::string why = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError(name + ": cannot open: " + why);
  }
  sqlite3_extended_result_codes(db_, 1);
}

Database::~Database() {
  if (db_ != nullptr) sqlite3_close_v2(db_);
}

void Database::exec(const std::string& sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string why = error != nullptr ? error : sqlite3_errmsg(db_);
    sqlite3_free(error);
    throw BagError(std::filesystem::path(path_).filename().string() + ": " + why);
  }
}

Statement Database::prepare(const std::string& sql) {
  return Statement(db_, sql, std::filesystem::path(path_).filename().string());
}

}  // namespace uwb::bag::detail
