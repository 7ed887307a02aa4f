// uwb_sim: DWM1001 emulators on pseudo-terminals over a simulated world (see sim/README.md).
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "uwb/sim/emulator.hpp"
#include "uwb/sim/scenario.hpp"

namespace {

uwb::sim::Emulator* g_emulator = nullptr;

extern "C" void on_signal(int) {
  if (g_emulator != nullptr) g_emulator->stop();
}

void install_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

const char* describe(const uwb::sim::LinkInfo& l) {
  if (l.protocol == uwb::config::Protocol::TiersAutocal) return l.initiator ? "initiator" : "responder";
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "uwb_sim: emulates the DWM1001 devices of a deployment file on pseudo-terminals, over a "
      "simulated world (moving anchors, tags, ranging noise, faults). Each device's port path "
      "becomes a symlink to its pty. Runs until SIGINT/SIGTERM or the configured steps."};
  std::string config_file, control, write_deployment, log_level = "info";
  long long steps = -1;
  long long seed = -1;
  app.add_option("--config", config_file, "Deployment file with a sim: section (YAML)")->required();
  app.add_option("--control", control,
                 "Create this FIFO for run-time faults: '<garbage|truncate|vanish|stuck_tlv|hang> <port> [amount]'");
  app.add_option("--write-deployment", write_deployment,
                 "Write a copy of the deployment whose device ports are the pty paths");
  app.add_option("--steps", steps, "Override sim.steps (0 = until a signal)")->check(CLI::NonNegativeNumber);
  app.add_option("--seed", seed, "Override sim.seed")->check(CLI::NonNegativeNumber);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "uwb_sim: %s\n", e.what());
    return 2;
  }

  auto logger = spdlog::stderr_color_mt("uwb_sim");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(log_level));

  uwb::sim::Scenario scenario;
  try {
    scenario = uwb::sim::load_scenario(config_file);
    if (steps >= 0) {
      scenario.steps = static_cast<uint64_t>(steps);
      if (steps > 0) scenario.duration_s = 0.0;
    }
    if (seed >= 0) scenario.world.seed = static_cast<uint64_t>(seed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uwb_sim: %s\n", e.what());
    return 2;
  }

  try {
    uwb::sim::EmulatorOptions options;
    options.control_fifo = control;
    options.write_deployment = write_deployment;
    uwb::sim::Emulator emulator(std::move(scenario), options);
    g_emulator = &emulator;
    install_signals();
    emulator.open();
    for (const auto& l : emulator.links()) {
      std::printf("uwb_sim: %s -> %s (%s %s %u %s)\n", l.port.c_str(), l.slave.c_str(),
                  uwb::config::to_string(l.protocol), uwb::config::to_string(l.role),
                  static_cast<unsigned>(l.id), describe(l));
    }
    if (!control.empty()) std::printf("uwb_sim: control FIFO %s\n", control.c_str());
    if (!write_deployment.empty()) std::printf("uwb_sim: wrote %s\n", write_deployment.c_str());
    std::printf("uwb_sim: ready\n");
    std::fflush(stdout);
    const int rc = emulator.run();
    g_emulator = nullptr;
    spdlog::info("stopped after {} steps", emulator.steps_done());
    return rc;
  } catch (const std::exception& e) {
    g_emulator = nullptr;
    std::fprintf(stderr, "uwb_sim: %s\n", e.what());
    return 1;
  }
}
