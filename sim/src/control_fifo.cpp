#include "uwb/sim/control_fifo.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace uwb::sim {

namespace fs = std::filesystem;

ControlFifo::ControlFifo(fs::path path) : path_(std::move(path)) {
  std::error_code ec;
  if (path_.has_parent_path()) fs::create_directories(path_.parent_path(), ec);
  const fs::file_status st = fs::symlink_status(path_, ec);
  if (fs::exists(st)) {
    if (st.type() != fs::file_type::fifo) {
      throw std::runtime_error("refusing to replace " + path_.string() + ": it exists and is not a FIFO");
    }
    fs::remove(path_, ec);  // a stale FIFO from an earlier run
  }
  if (::mkfifo(path_.c_str(), 0660) != 0) {
    throw std::runtime_error("cannot create control FIFO " + path_.string() + ": " + std::strerror(errno));
  }
  read_fd_ = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (read_fd_ >= 0) keep_open_fd_ = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
  if (read_fd_ < 0 || keep_open_fd_ < 0) {
    const std::string why = std::strerror(errno);
    if (read_fd_ >= 0) ::close(read_fd_);
    fs::remove(path_, ec);
    throw std::runtime_error("cannot open control FIFO " + path_.string() + ": " + why);
  }
}

ControlFifo::~ControlFifo() {
  if (read_fd_ >= 0) ::close(read_fd_);
  if (keep_open_fd_ >= 0) ::close(keep_open_fd_);
  std::error_code ec;
  fs::remove(path_, ec);
}

std::vector<std::string> ControlFifo::read_lines() {
  char buf[512];
  for (;;) {
    const ssize_t n = ::read(read_fd_, buf, sizeof buf);
    if (n > 0) {
      partial_.append(buf, static_cast<std::size_t>(n));
      if (partial_.size() > 65536) partial_.clear();  // nobody sends commands that long
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    break;
  }
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t nl; (nl = partial_.find('\n', start)) != std::string::npos; start = nl + 1) {
    std::string line = partial_.substr(start, nl - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) lines.push_back(std::move(line));
  }
  partial_.erase(0, start);
  return lines;
}

}  // namespace uwb::sim
