#include "uwb/sim/port_link.hpp"

#include <stdexcept>
#include <string>

#include <unistd.h>

namespace uwb::sim {

namespace fs = std::filesystem;

void make_port_link(const fs::path& link, const fs::path& target) {
  std::error_code ec;
  if (link.has_parent_path()) {
    fs::create_directories(link.parent_path(), ec);
    if (ec) throw std::runtime_error("cannot create " + link.parent_path().string() + ": " + ec.message());
  }
  const fs::file_status st = fs::symlink_status(link, ec);
  if (fs::exists(st) && !fs::is_symlink(st)) {
    throw std::runtime_error("refusing to replace " + link.string() +
                             ": it exists and is not a symlink");
  }
  // Create beside it, then rename over: the path is never missing or half-made.
  const fs::path tmp = link.string() + ".uwb_sim." + std::to_string(::getpid());
  fs::remove(tmp, ec);
  fs::create_symlink(target, tmp, ec);
  if (ec) throw std::runtime_error("cannot create symlink " + tmp.string() + ": " + ec.message());
  fs::rename(tmp, link, ec);
  if (ec) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    throw std::runtime_error("cannot create symlink " + link.string() + ": " + ec.message());
  }
}

bool remove_port_link(const fs::path& link, const fs::path& target) noexcept {
  std::error_code ec;
  if (!fs::is_symlink(fs::symlink_status(link, ec))) return false;
  const fs::path points_to = fs::read_symlink(link, ec);
  if (ec || points_to != target) return false;
  return fs::remove(link, ec);
}

}  // namespace uwb::sim
