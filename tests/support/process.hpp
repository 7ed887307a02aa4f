// Real processes for integration tests: start an executable of build/bin with arguments and
// environment, capture its output to a file, stop it with a signal, wait with a bound.
#pragma once

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <sys/types.h>

namespace uwb::test {

// build/bin, found from the test executable's own path (tests land in build/bin too).
std::string bin_dir();

class Process {
 public:
  // Starts `program` (a name in bin_dir() or a path) with `args`; the child's stdout and stderr go
  // to `log_file`. `env` entries are added to (or override) the test's environment.
  Process(const std::string& program, const std::vector<std::string>& args, const std::string& log_file,
          const std::map<std::string, std::string>& env = {});
  ~Process();  // SIGKILL if still running
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  void signal(int sig);
  // Waits for the exit; returns the exit status (or 128+signal), or nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  // SIGTERM, then SIGKILL after `grace`; returns the exit status.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));
  std::string output() const;  // what the child wrote so far
  const std::string& log_file() const { return log_file_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string log_file_;
};

// Runs to completion (bounded); returns {exit status, output}.
std::pair<int, std::string> run(const std::string& program, const std::vector<std::string>& args,
                                std::chrono::milliseconds timeout = std::chrono::milliseconds(20000),
                                const std::map<std::string, std::string>& env = {});

// A fresh directory under /tmp for one test, removed by the destructor.
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  // Writes `text` to `name` inside the directory and returns the full path.
  std::string write(const std::string& name, const std::string& text) const;

 private:
  std::string path_;
};

// The pid uwb_launch reported last for child `name` in its output `launch_out` ("started NAME
// (pid N" or "restarted NAME (pid N"), or -1.
pid_t last_started_pid(const std::string& launch_out, const std::string& name);

// Polls `pred` every 10 ms until it holds or `timeout` passes.
template <typename Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    struct timespec ts{0, 10 * 1000 * 1000};
    nanosleep(&ts, nullptr);
  }
  return pred();
}

}  // namespace uwb::test
