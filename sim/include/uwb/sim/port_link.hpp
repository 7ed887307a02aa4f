// The device's `port` path as a symlink to a pseudo-terminal.
#pragma once

#include <filesystem>

namespace uwb::sim {

// Makes `link` a symlink to `target`, atomically: creates the parent folder, replaces an existing
// symlink (stale or not), refuses to clobber anything else. Throws std::runtime_error.
void make_port_link(const std::filesystem::path& link, const std::filesystem::path& target);

// Removes `link` if it is a symlink to `target` (and not to someone else's pty). Returns whether
// it removed it. Never throws.
bool remove_port_link(const std::filesystem::path& link, const std::filesystem::path& target) noexcept;

}  // namespace uwb::sim
