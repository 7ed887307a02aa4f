// What every uwb-autocal executable shares: `--config FILE`, `--log-level`, `--help`, a one-line
// reason and a non-zero exit on bad configuration, logging, and a clean stop on SIGINT/SIGTERM.
#pragma once

#include <chrono>
#include <string>

#include "uwb/config/deployment.hpp"

// CLI11 is header-only and costs seconds of compile time in every file that includes it: only the
// files that build a command line include <CLI/CLI.hpp>.
namespace CLI {
class App;
}

namespace uwb::app {

struct CommonOptions {
  std::string config;            // --config FILE
  std::string log_level = "info";
};

// Adds --config (required when `config_required`) and --log-level to `cli`.
void add_common_options(CLI::App& cli, CommonOptions& options, bool config_required = true);

// Sets up spdlog for `program` at `level` ("trace".."off"); throws CLI::ValidationError on a bad level.
void setup_logging(const std::string& program, const std::string& level);

// Loads the deployment; on a ConfigError prints "<program>: <reason>" to stderr and exits 2.
config::Deployment load_deployment_or_exit(const std::string& program, const std::string& file);

// Prints "<program>: <reason>" to stderr and exits with `code`.
[[noreturn]] void fail(const std::string& program, const std::string& reason, int code = 2);

// SIGINT/SIGTERM set a flag; waiting functions return early when it is set.
void install_signal_handlers();
bool stop_requested();
void request_stop();
// Sleeps up to `d`; returns false if a stop was requested meanwhile.
bool sleep_unless_stopped(std::chrono::milliseconds d);

}  // namespace uwb::app
