// Pseudo-terminals for the serial tests: the test holds the master side (the "device"), the code
// under test opens the slave by path, usually through a symlink as the emulator makes it.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

namespace uwb::bridge::test {

class Pty {
 public:
  Pty() {
    int slave = -1;
    char name[256] = {};
    if (::openpty(&master_, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    ::close(slave);  // the code under test opens it by path
    slave_path_ = name;
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  }
  ~Pty() { close(); }
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  void close() {
    if (master_ >= 0) ::close(master_);
    master_ = -1;
  }
  const std::string& slave_path() const { return slave_path_; }
  int master() const { return master_; }

  void write(const std::string& s) const {
    std::size_t done = 0;
    while (done < s.size()) {
      const ssize_t n = ::write(master_, s.data() + done, s.size() - done);
      if (n > 0) done += static_cast<std::size_t>(n);
      else std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  void write(const std::vector<uint8_t>& b) const { write(std::string(b.begin(), b.end())); }

  // Reads what arrives within `timeout` (returns early once `want` bytes are in).
  std::string read(std::chrono::milliseconds timeout, std::size_t want = SIZE_MAX) const {
    std::string out;
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (out.size() < want) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      pollfd p{master_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
      char buf[512];
      const ssize_t n = (p.revents & POLLIN) ? ::read(master_, buf, sizeof buf) : -1;
      if (n > 0) {
        out.append(buf, static_cast<std::size_t>(n));
      } else {  // POLLHUP/EIO: no slave open (yet); keep waiting until the timeout
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
    return out;
  }

 private:
  int master_ = -1;
  std::string slave_path_;
};

// A temporary directory, removed at the end.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/uwb-bridge-test-XXXXXX";
    if (!::mkdtemp(tmpl)) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// Points `link` at `target`, replacing an existing link.
inline void point_link(const std::string& link, const std::string& target) {
  std::error_code ec;
  std::filesystem::remove(link, ec);
  std::filesystem::create_symlink(target, link);
}

}  // namespace uwb::bridge::test
