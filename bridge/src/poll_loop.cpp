#include "uwb/bridge/poll_loop.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace uwb::bridge {

PollLoop::PollLoop() : wake_fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (wake_fd_ < 0) throw std::system_error(errno, std::generic_category(), "poll loop: eventfd");
}

PollLoop::~PollLoop() { ::close(wake_fd_); }

void PollLoop::add(DeviceRunner& runner) { runners_.push_back(&runner); }

void PollLoop::post(std::function<void()> fn) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    posted_.push_back(std::move(fn));
  }
  wake();
}

void PollLoop::wake() {
  const uint64_t one = 1;
  // A full counter (never in practice) or EAGAIN still leaves the fd readable: nothing to do.
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
}

void PollLoop::drain_wake_fd() {
  uint64_t value;
  [[maybe_unused]] const ssize_t n = ::read(wake_fd_, &value, sizeof value);
}

void PollLoop::run_once(Duration max_wait) {
  TimePoint now = Clock::now();
  for (DeviceRunner* r : runners_) r->on_tick(now);  // due timers, first opens

  TimePoint until = now + (max_wait > Duration::zero() ? max_wait : Duration::zero());
  std::vector<pollfd> fds;
  fds.reserve(runners_.size() + 1);
  fds.push_back(pollfd{wake_fd_, POLLIN, 0});
  std::vector<DeviceRunner*> polled;
  polled.reserve(runners_.size());
  for (DeviceRunner* r : runners_) {
    if (const auto d = r->next_deadline(); d && *d < until) until = *d;
    if (r->fd() >= 0) {
      fds.push_back(pollfd{r->fd(), r->poll_events(), 0});
      polled.push_back(r);
    }
  }
  const Duration wait = until > now ? until - now : Duration::zero();
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(wait).count();
  const timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
  const int n = ::ppoll(fds.data(), fds.size(), &ts, nullptr);

  now = Clock::now();
  if (n > 0) {
    if (fds[0].revents) drain_wake_fd();
    for (std::size_t i = 0; i < polled.size(); ++i) polled[i]->on_poll(fds[i + 1].revents, now);
  }
  std::vector<std::function<void()>> work;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    work.swap(posted_);
  }
  for (auto& fn : work) fn();
  now = Clock::now();
  for (DeviceRunner* r : runners_) r->on_tick(now);
}

}  // namespace uwb::bridge
