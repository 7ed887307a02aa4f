// Samples CPU time and resident memory of processes from /proc, once per period, on its own thread.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <sys/types.h>

namespace uwb::bench {

struct ProcUsage {
  double cpu_s = 0;     // utime + stime, seconds
  double rss_mib = 0;   // VmRSS
};

// One reading of /proc/<pid>/stat and /proc/<pid>/status; nullopt once the process is gone.
std::optional<ProcUsage> read_proc_usage(pid_t pid);

struct Sample {
  double t_s = 0;                              // seconds since the sampler started
  std::vector<std::optional<ProcUsage>> usage; // per watched process
};

class ProcSampler {
 public:
  struct Watched {
    std::string name;
    pid_t pid;
  };
  ProcSampler(std::vector<Watched> processes, std::chrono::milliseconds period);
  ~ProcSampler();  // stops the thread
  ProcSampler(const ProcSampler&) = delete;
  ProcSampler& operator=(const ProcSampler&) = delete;

  void stop();
  const std::vector<Watched>& processes() const { return processes_; }
  std::vector<Sample> samples() const;
  double now_s() const;  // on the samples' time axis

 private:
  void run();
  std::vector<Watched> processes_;
  std::chrono::milliseconds period_;
  std::chrono::steady_clock::time_point start_;
  mutable std::mutex mutex_;
  std::vector<Sample> samples_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace uwb::bench
