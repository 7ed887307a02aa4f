#include "db_file_check.hpp"

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "uwb/bag/bag_error.hpp"

namespace uwb::bag::detail {
namespace {

uint32_t big_endian(const uint8_t* p, int bytes) {
  uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

void check_db_file(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) throw BagError(name + ": missing (" + ec.message() + ")");
  std::array<uint8_t, 100> header{};
  std::ifstream in(file, std::ios::binary);
  if (size < header.size() || !in.read(reinterpret_cast<char*>(header.data()), header.size()))
    throw BagError(name + ": " + std::to_string(size) + " bytes, shorter than an SQLite header: the file is truncated");
  if (std::memcmp(header.data(), "SQLite format 3", 16) != 0) throw BagError(name + ": not an SQLite database");
  const uint32_t raw_page = big_endian(&header[16], 2);
  const uintmax_t page = raw_page == 1 ? 65536u : raw_page;
  if (page < 512 || page > 65536 || (page & (page - 1)) != 0)
    throw BagError(name + ": page size " + std::to_string(page) + " in its header: the file is damaged");
  if (size % page != 0)
    throw BagError(name + ": " + std::to_string(size) + " bytes, not a whole number of " + std::to_string(page) +
                   "-byte pages: the file is truncated");
  // The header's page count holds when its change counter matches "version-valid-for"; a
  // write-ahead log beside the file may hold pages the file does not have yet.
  const bool count_valid = big_endian(&header[24], 4) == big_endian(&header[92], 4);
  const bool wal = std::filesystem::exists(file.string() + "-wal", ec);
  const uintmax_t pages = big_endian(&header[28], 4);
  if (count_valid && !wal && pages * page > size)
    throw BagError(name + ": " + std::to_string(size) + " bytes, its header says " + std::to_string(pages * page) +
                   ": the file is truncated");
}

}  // namespace uwb::bag::detail
