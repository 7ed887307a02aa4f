// PollLoop: drives any number of DeviceRunners from one thread with ppoll(). run_once() waits for
// port I/O, the earliest runner deadline, a wake-up or max_wait, whichever comes first, then
// dispatches I/O, runs posted functions and the runners' timers. Other threads (e.g. DDS listener
// callbacks delivering a START command) hand work to the loop with post(), which wakes it.
//
//   PollLoop loop;  loop.add(runner_a);  loop.add(runner_b);
//   while (!stop) { loop.run_once(100ms); for (auto* r : runners) publish(r->take_events()); }
#pragma once

#include <functional>
#include <mutex>
#include <vector>

#include "uwb/bridge/clock.hpp"
#include "uwb/bridge/device_runner.hpp"

namespace uwb::bridge {

class PollLoop {
 public:
  // std::system_error when no eventfd can be made.
  PollLoop();
  ~PollLoop();
  PollLoop(const PollLoop&) = delete;
  PollLoop& operator=(const PollLoop&) = delete;

  // Not owned: the runner must outlive its use by the loop. Call from the loop's thread.
  void add(DeviceRunner& runner);
  void run_once(Duration max_wait);

  // Thread-safe: fn runs on the loop's thread during the next run_once(), which it wakes.
  void post(std::function<void()> fn);
  // Thread-safe: makes a run_once() in progress return soon.
  void wake();

 private:
  void drain_wake_fd();

  std::vector<DeviceRunner*> runners_;
  int wake_fd_ = -1;
  std::mutex mutex_;
  std::vector<std::function<void()>> posted_;
};

}  // namespace uwb::bridge
