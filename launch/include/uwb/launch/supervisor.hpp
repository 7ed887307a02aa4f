// Runs the processes of a LaunchPlan as children, each in its own process group with its output
// in <log_dir>/<name>.log: restarts a crashed one (non-zero exit or signal) with backoff as its
// policy says, reports every start, exit and restart through a callback, and stops them all
// (SIGTERM to the group, SIGKILL after the plan's grace). Single-threaded: call poll() often.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <sys/types.h>

#include "uwb/launch/launch_plan.hpp"

namespace uwb::launch {

struct ChildState {
  ProcessSpec spec;
  pid_t pid = -1;                  // -1 when not running
  int starts = 0;
  int restarts = 0;                // starts after a crash
  int consecutive_crashes = 0;
  bool done = false;               // exited and will not be started again
  std::optional<int> last_status;  // exit code, or 128 + signal
  std::chrono::steady_clock::time_point started_at{};
  std::chrono::steady_clock::time_point next_start{};  // when pending
};

class Supervisor {
 public:
  using Report = std::function<void(const std::string&)>;

  Supervisor(LaunchPlan plan, std::string log_dir, Report report);
  ~Supervisor();  // stop_all()
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // Reaps exited children, restarts the due ones and starts those waiting for the device ports.
  void poll();
  // True once an ends_launch process has exited (or a failure ends the launch).
  bool finished() const { return finished_; }
  // 0 when the launch ended as planned; non-zero after a failure (the reason was reported).
  int exit_code() const { return exit_code_; }
  // SIGTERM to every running child, SIGKILL to those still there after the grace; waits for all.
  void stop_all();

  const std::vector<ChildState>& children() const { return children_; }
  int total_restarts() const;
  const std::string& log_dir() const { return log_dir_; }
  std::string log_file(const ChildState& c) const;

 private:
  void start(ChildState& c);
  void on_exit(ChildState& c, int status);
  bool ports_ready() const;

  LaunchPlan plan_;
  std::string log_dir_;
  Report report_;
  std::vector<ChildState> children_;
  std::chrono::steady_clock::time_point created_;
  std::optional<std::chrono::steady_clock::time_point> last_first_start_;  // for plan_.start_spacing
  bool finished_ = false;
  int exit_code_ = 0;
  bool stopping_ = false;
};

// Backoff before restart number `crashes` (1, 2, ...): 0.5 s doubling up to `max` (8 s by default;
// a `max` below 0.5 s is the backoff of every restart).
std::chrono::milliseconds restart_backoff(int crashes, std::chrono::milliseconds max = std::chrono::milliseconds(8000));
// "exit 3", "signal 9 (Killed)".
std::string describe_status(int status);

}  // namespace uwb::launch
