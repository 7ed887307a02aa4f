#include "uwb/app/cli.hpp"

#include <atomic>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace uwb::app {
namespace {
std::atomic<bool> g_stop{false};
std::mutex g_mutex;
std::condition_variable g_cv;

extern "C" void on_signal(int) { g_stop.store(true); }
}  // namespace

void add_common_options(CLI::App& cli, CommonOptions& options, bool config_required) {
  auto* opt = cli.add_option("--config", options.config, "Deployment file (YAML), see deploy/demo.yaml");
  if (config_required) opt->required();
  cli.add_option("--log-level", options.log_level, "trace, debug, info, warn, error or off")
      ->capture_default_str();
}

void setup_logging(const std::string& program, const std::string& level) {
  const auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off")
    throw CLI::ValidationError("--log-level", "unknown level '" + level + "'");
  auto logger = spdlog::stderr_color_mt(program);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(lvl);
  spdlog::set_default_logger(logger);
}

config::Deployment load_deployment_or_exit(const std::string& program, const std::string& file) {
  try {
    return config::load_deployment(file);
  } catch (const config::ConfigError& e) {
    fail(program, e.what());
  }
}

void fail(const std::string& program, const std::string& reason, int code) {
  std::fprintf(stderr, "%s: %s\n", program.c_str(), reason.c_str());
  std::fflush(stderr);
  std::exit(code);
}

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool stop_requested() { return g_stop.load(); }

void request_stop() {
  g_stop.store(true);
  g_cv.notify_all();
}

bool sleep_unless_stopped(std::chrono::milliseconds d) {
  // Signal handlers cannot notify a condition variable safely: poll the flag in short slices.
  const auto until = std::chrono::steady_clock::now() + d;
  std::unique_lock<std::mutex> lock(g_mutex);
  while (!g_stop.load()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= until) return true;
    g_cv.wait_for(lock, std::min<std::chrono::steady_clock::duration>(until - now, std::chrono::milliseconds(50)));
  }
  return false;
}

}  // namespace uwb::app
