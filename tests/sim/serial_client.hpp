// The host side of a serial port, with plain termios, as a bridge would open it.
#pragma once

#include <cerrno>
#include <chrono>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

namespace uwb::sim::testing {

class SerialClient {
 public:
  explicit SerialClient(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) return;
    termios t{};
    ::tcgetattr(fd_, &t);
    ::cfmakeraw(&t);
    ::cfsetispeed(&t, B115200);
    ::cfsetospeed(&t, B115200);
    t.c_cflag |= CLOCAL | CREAD;
    ::tcsetattr(fd_, TCSANOW, &t);
  }
  ~SerialClient() {
    if (fd_ >= 0) ::close(fd_);
  }
  SerialClient(const SerialClient&) = delete;
  SerialClient& operator=(const SerialClient&) = delete;

  bool ok() const { return fd_ >= 0; }
  bool hung_up() const { return hung_up_; }

  bool write(std::string_view bytes) { return ::write(fd_, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size()); }

  // Reads until `needle` has been seen (or the timeout, or hang-up); returns everything up to and
  // including it. Bytes after it stay for the next read.
  std::string read_until(std::string_view needle, double timeout_s) {
    const auto end = deadline(timeout_s);
    std::string got;
    got.swap(pending_);
    while (got.find(needle) == std::string::npos && std::chrono::steady_clock::now() < end && !hung_up_) {
      read_some(got, end);
    }
    const std::size_t at = got.find(needle);
    if (at != std::string::npos) {
      pending_ = got.substr(at + needle.size());
      got.resize(at + needle.size());
    }
    return got;
  }

  std::string read_for(double seconds) {
    const auto end = deadline(seconds);
    std::string got;
    got.swap(pending_);
    while (std::chrono::steady_clock::now() < end && !hung_up_) read_some(got, end);
    return got;
  }

  // Reads for `seconds` and splits "\r\n" lines, each with its arrival time (seconds from now).
  std::vector<std::pair<double, std::string>> lines_for(double seconds) {
    const auto start = std::chrono::steady_clock::now();
    const auto end = deadline(seconds);
    std::vector<std::pair<double, std::string>> lines;
    std::string buf;
    buf.swap(pending_);
    while (std::chrono::steady_clock::now() < end && !hung_up_) {
      read_some(buf, end);
      for (std::size_t nl; (nl = buf.find("\r\n")) != std::string::npos;) {
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        lines.emplace_back(t, buf.substr(0, nl));
        buf.erase(0, nl + 2);
      }
    }
    pending_ = std::move(buf);  // a line still coming
    return lines;
  }

 private:
  static std::chrono::steady_clock::time_point deadline(double seconds) {
    return std::chrono::steady_clock::now() +
           std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
  }
  void read_some(std::string& got, std::chrono::steady_clock::time_point end) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    pollfd p{fd_, POLLIN, 0};
    const int rc = ::poll(&p, 1, static_cast<int>(std::max<long>(1, left.count())));
    if (rc <= 0) return;
    char buf[4096];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n > 0) got.append(buf, static_cast<std::size_t>(n));
    else if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) hung_up_ = true;
  }

  int fd_ = -1;
  bool hung_up_ = false;
  std::string pending_;  // read past the needle of read_until
};

// Waits until pred() holds or the timeout passes; returns pred().
template <typename Pred>
bool eventually(Pred pred, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(timeout_s));
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace uwb::sim::testing
