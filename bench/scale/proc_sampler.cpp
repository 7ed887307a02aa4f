#include "proc_sampler.hpp"

#include <fstream>
#include <sstream>

#include <unistd.h>

namespace uwb::bench {

std::optional<ProcUsage> read_proc_usage(pid_t pid) {
  const std::string base = "/proc/" + std::to_string(pid);
  std::ifstream stat(base + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return std::nullopt;
  // The command name (field 2) is in parentheses and may hold spaces: fields restart after the last ')'.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(line.substr(close + 2));
  std::string state;
  fields >> state;
  if (state == "Z" || state == "X") return std::nullopt;  // exited, not yet reaped
  // After the state: ppid pgrp session tty_nr tpgid flags minflt cminflt majflt cmajflt utime stime.
  unsigned long long v[12] = {};
  for (auto& x : v) fields >> x;
  if (!fields) return std::nullopt;
  ProcUsage u;
  u.cpu_s = static_cast<double>(v[10] + v[11]) / static_cast<double>(::sysconf(_SC_CLK_TCK));

  std::ifstream status(base + "/status");
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) {
      std::istringstream kb(line.substr(6));
      double k = 0;
      kb >> k;
      u.rss_mib = k / 1024.0;
      return u;
    }
  }
  return std::nullopt;
}

ProcSampler::ProcSampler(std::vector<Watched> processes, std::chrono::milliseconds period)
    : processes_(std::move(processes)), period_(period), start_(std::chrono::steady_clock::now()),
      thread_([this] { run(); }) {}

ProcSampler::~ProcSampler() { stop(); }

void ProcSampler::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

std::vector<Sample> ProcSampler::samples() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return samples_;
}

double ProcSampler::now_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProcSampler::run() {
  auto next = start_;
  while (!stop_) {
    Sample s;
    s.t_s = now_s();
    for (const Watched& w : processes_) s.usage.push_back(read_proc_usage(w.pid));
    {
      std::lock_guard<std::mutex> lock(mutex_);
      samples_.push_back(std::move(s));
    }
    next += period_;
    while (!stop_ && std::chrono::steady_clock::now() < next)
      std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
          next - std::chrono::steady_clock::now(), std::chrono::milliseconds(50)));
  }
}

}  // namespace uwb::bench
