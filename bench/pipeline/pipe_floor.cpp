#include "pipe_floor.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

namespace uwb::bench {

namespace {

bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool read_all(int fd, char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

}  // namespace

std::optional<std::vector<double>> pipe_round_trips(int samples, double rate_hz, std::size_t bytes, std::string& why) {
  int ping[2], pong[2];
  if (::pipe(ping) != 0 || ::pipe(pong) != 0) {
    why = std::string("pipe: ") + std::strerror(errno);
    return std::nullopt;
  }
  const pid_t child = ::fork();
  if (child < 0) {
    why = std::string("fork: ") + std::strerror(errno);
    return std::nullopt;
  }
  std::vector<char> buf(bytes, 'x');
  if (child == 0) {
    ::close(ping[1]);
    ::close(pong[0]);
    while (read_all(ping[0], buf.data(), bytes) && write_all(pong[1], buf.data(), bytes)) {
    }
    ::_exit(0);
  }
  ::close(ping[0]);
  ::close(pong[1]);
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  std::vector<double> rtt;
  rtt.reserve(static_cast<std::size_t>(samples));
  auto next = Clock::now();
  for (int i = 0; i < samples; ++i) {
    std::this_thread::sleep_until(next);
    next += period;
    const auto t0 = Clock::now();
    if (!write_all(ping[1], buf.data(), bytes) || !read_all(pong[0], buf.data(), bytes)) {
      why = "the pipe echo child stopped answering";
      break;
    }
    rtt.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  ::close(ping[1]);  // the child reads EOF and exits
  ::close(pong[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  if (static_cast<int>(rtt.size()) < samples) return std::nullopt;
  return rtt;
}

}  // namespace uwb::bench
