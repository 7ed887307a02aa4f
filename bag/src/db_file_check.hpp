// A cut SQLite file is not always an error to sqlite (a cut inside free space reads fine, a cut at
// a page boundary reads as fewer rows): the file's own header says how long it must be.
#pragma once

#include <filesystem>

namespace uwb::bag::detail {

// Throws BagError("<name>: ...") when `file` is not an SQLite database, is not a whole number of
// pages, or is shorter than its header's page count.
void check_db_file(const std::filesystem::path& file);

}  // namespace uwb::bag::detail
