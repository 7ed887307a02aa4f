#include "uwb/launch/supervisor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <thread>

namespace uwb::launch {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr auto kHealthyUptime = std::chrono::seconds(10);  // then the backoff starts over

std::string last_lines(const std::string& file, size_t n) {
  std::ifstream in(file);
  std::deque<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    lines.push_back(line);
    if (lines.size() > n) lines.pop_front();
  }
  std::string out;
  for (const auto& l : lines) out += "    | " + l + "\n";
  return out;
}

}  // namespace

std::chrono::milliseconds restart_backoff(int crashes, std::chrono::milliseconds max) {
  const long cap = static_cast<long>(max.count());
  long ms = 500;
  for (int i = 1; i < crashes && ms < cap; ++i) ms *= 2;
  return std::chrono::milliseconds(std::min(ms, cap));
}

std::string describe_status(int status) {
  if (status > 128) {
    const int sig = status - 128;
    const char* name = ::strsignal(sig);
    return "signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : "");
  }
  return "exit " + std::to_string(status);
}

Supervisor::Supervisor(LaunchPlan plan, std::string log_dir, Report report)
    : plan_(std::move(plan)), log_dir_(std::move(log_dir)), report_(std::move(report)), created_(Clock::now()) {
  std::error_code ec;
  fs::create_directories(log_dir_, ec);
  if (ec) throw std::runtime_error("cannot create the log folder " + log_dir_ + ": " + ec.message());
  for (const auto& spec : plan_.processes) {
    ChildState c;
    c.spec = spec;
    c.next_start = created_;
    children_.push_back(std::move(c));
  }
}

Supervisor::~Supervisor() { stop_all(); }

std::string Supervisor::log_file(const ChildState& c) const { return log_dir_ + "/" + c.spec.name + ".log"; }

int Supervisor::total_restarts() const {
  int n = 0;
  for (const auto& c : children_) n += c.restarts;
  return n;
}

bool Supervisor::ports_ready() const {
  for (const auto& p : plan_.ports) {
    std::error_code ec;
    if (!fs::exists(p, ec)) return false;
  }
  return true;
}

void Supervisor::start(ChildState& c) {
  const std::string log = log_file(c);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    report_("cannot write " + log + ": " + std::strerror(errno) + "; " + c.spec.name + " not started");
    c.done = true;
    return;
  }
  std::vector<std::string> argv_s{c.spec.executable};
  argv_s.insert(argv_s.end(), c.spec.args.begin(), c.spec.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string domain = std::to_string(plan_.domain_id);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd);
    report_(c.spec.name + ": fork failed: " + std::strerror(errno));
    c.next_start = Clock::now() + restart_backoff(++c.consecutive_crashes, c.spec.max_backoff);
    return;
  }
  if (pid == 0) {
    ::setpgid(0, 0);                   // its own group: a stop reaches its children too
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // and it does not outlive a killed supervisor
    if (::getppid() != parent) ::_exit(126);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, 0);
    // Nothing else of ours: without this the child would keep uwb_launch's own DDS sockets (Fast
    // DDS does not open them close-on-exec), holding uwb_launch's ports for as long as it runs.
    ::close_range(3, ~0U, 0);
    ::signal(SIGPIPE, SIG_DFL);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::setenv("ROS_DOMAIN_ID", domain.c_str(), 1);
    ::execv(argv_s[0].c_str(), argv.data());
    std::fprintf(stderr, "uwb_launch: exec %s: %s\n", argv_s[0].c_str(), std::strerror(errno));
    ::_exit(127);
  }
  ::close(fd);
  ::setpgid(pid, pid);  // also from here, so a stop right after fork reaches the group
  c.pid = pid;
  c.started_at = Clock::now();
  if (c.starts > 0) ++c.restarts;
  ++c.starts;
  report_(std::string(c.starts > 1 ? "restarted " : "started ") + c.spec.name + " (pid " + std::to_string(pid) +
          (c.starts > 1 ? ", restart " + std::to_string(c.restarts) : std::string()) + ")");
}

void Supervisor::on_exit(ChildState& c, int status) {
  const pid_t pid = c.pid;
  c.pid = -1;
  c.last_status = status;
  if (stopping_) {
    c.done = true;
    return;
  }
  const bool crashed = status != 0;
  const std::string what = c.spec.name + " (pid " + std::to_string(pid) + ") ended: " + describe_status(status);
  if (c.spec.ends_launch) {
    c.done = true;
    finished_ = true;
    if (crashed) {
      exit_code_ = 1;
      report_(what + "; the launch ends with it\n" + last_lines(log_file(c), 5));
    } else {
      report_(what + "; the launch is complete");
    }
    return;
  }
  const bool restart = c.spec.restart == RestartPolicy::Always ||
                       (c.spec.restart == RestartPolicy::OnFailure && crashed);
  if (!restart) {
    c.done = true;
    report_(what + (crashed ? "; not restarted (restart: " + std::string(to_string(c.spec.restart)) + ")\n" +
                                  last_lines(log_file(c), 5)
                            : std::string("")));
    return;
  }
  if (Clock::now() - c.started_at > kHealthyUptime) c.consecutive_crashes = 0;
  if (c.restarts >= c.spec.max_restarts) {
    c.done = true;
    report_(what + "; giving up after " + std::to_string(c.restarts) + " restarts (max_restarts)\n" +
            last_lines(log_file(c), 5));
    return;
  }
  const auto delay = restart_backoff(++c.consecutive_crashes, c.spec.max_backoff);
  c.next_start = Clock::now() + delay;
  report_(what + "; restarting in " + std::to_string(delay.count()) + " ms (see " + log_file(c) + ")" +
          (crashed ? "\n" + last_lines(log_file(c), 3) : std::string()));
}

void Supervisor::poll() {
  for (auto& c : children_) {
    if (c.pid <= 0) continue;
    int st = 0;
    const pid_t r = ::waitpid(c.pid, &st, WNOHANG);
    if (r == c.pid) on_exit(c, WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st));
  }
  if (finished_ || stopping_) return;
  const auto now = Clock::now();
  bool ready_checked = false, ready = false;
  for (auto& c : children_) {
    if (c.done || c.pid > 0 || now < c.next_start) continue;
    if (c.spec.wait_for_ports && c.starts == 0) {
      if (!ready_checked) {
        ready = ports_ready();
        ready_checked = true;
      }
      if (!ready) {
        if (now - created_ > plan_.port_timeout) {
          std::string missing;
          for (const auto& p : plan_.ports)
            if (std::error_code ec; !fs::exists(p, ec)) missing += " " + p;
          report_("the device ports did not appear within " + std::to_string(plan_.port_timeout.count() / 1000) +
                  " s:" + missing);
          finished_ = true;
          exit_code_ = 1;
          return;
        }
        continue;
      }
    }
    // First starts one start_spacing apart (restarts are spaced by their backoff already).
    if (c.starts == 0 && plan_.start_spacing.count() > 0) {
      if (last_first_start_ && now - *last_first_start_ < plan_.start_spacing) continue;
      last_first_start_ = now;
    }
    start(c);
  }
  bool any_left = false;
  for (const auto& c : children_) any_left = any_left || !c.done;
  if (!any_left) {
    finished_ = true;
    report_("every process has ended");
  }
}

void Supervisor::stop_all() {
  stopping_ = true;
  bool any = false;
  for (auto& c : children_)
    if (c.pid > 0) {
      ::kill(-c.pid, SIGTERM);
      ::kill(c.pid, SIGTERM);
      any = true;
    }
  if (!any) return;
  const auto until = Clock::now() + plan_.grace;
  while (true) {
    bool running = false;
    for (auto& c : children_) {
      if (c.pid <= 0) continue;
      int st = 0;
      if (::waitpid(c.pid, &st, WNOHANG) == c.pid)
        on_exit(c, WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st));
      else
        running = true;
    }
    if (!running) return;
    if (Clock::now() >= until) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (auto& c : children_)
    if (c.pid > 0) {
      report_(c.spec.name + " (pid " + std::to_string(c.pid) + ") ignored SIGTERM for " +
              std::to_string(plan_.grace.count()) + " ms: SIGKILL");
      ::kill(-c.pid, SIGKILL);
      ::kill(c.pid, SIGKILL);
      int st = 0;
      ::waitpid(c.pid, &st, 0);
      on_exit(c, WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st));
    }
}

}  // namespace uwb::launch
