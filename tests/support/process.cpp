#include "process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace uwb::test {
namespace fs = std::filesystem;

std::string bin_dir() { return fs::canonical("/proc/self/exe").parent_path().string(); }

Process::Process(const std::string& program, const std::vector<std::string>& args, const std::string& log_file,
                 const std::map<std::string, std::string>& env)
    : log_file_(log_file) {
  const std::string path = program.find('/') == std::string::npos ? bin_dir() + "/" + program : program;
  std::vector<std::string> argv_s{path};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  const int fd = ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot create " + log_file + ": " + std::strerror(errno));
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid_ == 0) {
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, 0);
    ::setpgid(0, 0);  // its own group: a stop reaches its children too
    for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(path.c_str(), argv.data());
    std::fprintf(stderr, "exec %s: %s\n", path.c_str(), std::strerror(errno));
    ::_exit(127);
  }
  ::close(fd);
}

Process::~Process() {
  if (running()) {
    ::kill(-pid_, SIGKILL);
    ::kill(pid_, SIGKILL);
    wait(std::chrono::milliseconds(5000));
  }
}

bool Process::running() {
  if (status_) return false;
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return false;
  }
  return r == 0;
}

void Process::signal(int sig) {
  if (running()) ::kill(pid_, sig);
}

std::optional<int> Process::wait(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return status_;
}

int Process::stop(std::chrono::milliseconds grace) {
  signal(SIGTERM);
  if (auto st = wait(grace)) return *st;
  ::kill(-pid_, SIGKILL);
  ::kill(pid_, SIGKILL);
  return wait(std::chrono::milliseconds(5000)).value_or(-1);
}

std::string Process::output() const {
  std::ifstream in(log_file_);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::pair<int, std::string> run(const std::string& program, const std::vector<std::string>& args,
                                std::chrono::milliseconds timeout, const std::map<std::string, std::string>& env) {
  TempDir dir("run");
  Process p(program, args, dir.file("out.log"), env);
  auto st = p.wait(timeout);
  const int status = st ? *st : p.stop();
  return {st ? status : -1, p.output()};
}

TempDir::TempDir(const std::string& tag) {
  std::string templ = (fs::temp_directory_path() / ("uwb_test_" + tag + "_XXXXXX")).string();
  if (::mkdtemp(templ.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = templ;
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string TempDir::write(const std::string& name, const std::string& text) const {
  const std::string p = file(name);
  std::ofstream(p) << text;
  return p;
}

pid_t last_started_pid(const std::string& launch_out, const std::string& name) {
  const std::string key = "started " + name + " (pid ";
  pid_t pid = -1;
  for (size_t at = launch_out.find(key); at != std::string::npos; at = launch_out.find(key, at + 1)) {
    const char* digits = launch_out.c_str() + at + key.size();
    char* end = nullptr;
    const long n = std::strtol(digits, &end, 10);
    if (end != digits) pid = static_cast<pid_t>(n);
  }
  return pid;
}

}  // namespace uwb::test
