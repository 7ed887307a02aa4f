// uwb_launch: starts every participant of a deployment as its own process, supervises them, and
// with --report writes the demo report (see launch/README.md).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "uwb/app/cli.hpp"
#include "uwb/config/yaml_reader.hpp"
#include "uwb/launch/demo_monitor.hpp"
#include "uwb/launch/demo_report.hpp"
#include "uwb/launch/launch_plan.hpp"
#include "uwb/launch/progress_view.hpp"
#include "uwb/launch/supervisor.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr const char* kProgram = "uwb_launch";

struct SimFacts {
  std::string ground_truth;  // empty: none
  uint64_t steps = 0;
};

// sim.steps as uwb_sim bounds it (sim/src/scenario.cpp).
constexpr long kMaxSimSteps = 1000000000L;

SimFacts sim_facts(const uwb::config::Deployment& d) {
  SimFacts f;
  const YAML::Node sim = d.root ? d.root["sim"] : YAML::Node();
  if (!sim || !sim.IsMap()) return f;
  const uwb::config::YamlReader r(d.file.string(), d.file.parent_path());
  try {
    if (sim["steps"]) f.steps = static_cast<uint64_t>(r.integer(sim["steps"], "sim.steps", 0, kMaxSimSteps));
    if (sim["ground_truth"]) f.ground_truth = r.path(sim["ground_truth"], "sim.ground_truth");
  } catch (const uwb::config::ConfigError&) {
    // uwb_sim reports a bad sim: section itself, with the key.
  }
  return f;
}

uwb::launch::AnalysisSetup analysis_setup(const uwb::config::Deployment& d) {
  uwb::launch::AnalysisSetup s;
  for (const auto& a : d.anchors) {
    s.anchor_ids.push_back(a.id);
    s.fixed_frame = s.fixed_frame || a.fixed;
  }
  s.dimensions = d.calibrator.dimensions;
  s.tag_dimensions = d.localizer.dimensions;
  return s;
}

// UWB_RUN_DIR for this process and its children: the caller's, else /tmp/uwb_launch_<pid>.
void choose_run_dir() {
  const char* env = std::getenv(uwb::config::kRunDirVariable);
  if (env != nullptr && *env != '\0') return;
  ::setenv(uwb::config::kRunDirVariable, fmt::format("/tmp/uwb_launch_{}", ::getpid()).c_str(), 1);
}

std::string plot_script() {
  if (const char* env = std::getenv("UWB_PLOT_SCRIPT")) return env;
  return UWB_PLOT_SCRIPT;
}

// The terminal: event lines, and a progress line rewritten in place on a terminal.
class Terminal {
 public:
  explicit Terminal(bool quiet) : quiet_(quiet), tty_(::isatty(1) == 1) {}
  void event(const std::string& text) {
    clear();
    std::printf("uwb_launch: %s\n", text.c_str());
    std::fflush(stdout);
  }
  void progress(const std::string& line) {
    if (quiet_) return;
    const auto now = Clock::now();
    if (tty_) {
      clear();
      std::printf("%s", line.substr(0, 200).c_str());
      shown_ = true;
    } else if (now - last_ >= std::chrono::seconds(5)) {
      std::printf("%s\n", line.c_str());
      last_ = now;
    }
    std::fflush(stdout);
  }
  void clear() {
    if (shown_) std::printf("\r\033[K");
    shown_ = false;
  }

 private:
  bool quiet_, tty_, shown_ = false;
  Clock::time_point last_{};
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli(
      "uwb_launch: starts every participant of a deployment file as its own process (uwb_sim, one\n"
      "uwb_bridge per anchor device and one for the tags, uwb_calibrator, uwb_localizer; or the\n"
      "launch: section's list), restarts crashed ones with backoff, stops them all on SIGINT/SIGTERM,\n"
      "and ends when the simulation does. Shows live progress; --report DIR writes the demo report\n"
      "(CSV files, summary table, plots).",
      kProgram);
  std::string file, report_dir, log_level = "warn";
  bool quiet = false;
  cli.add_option("FILE", file, "Deployment file (YAML), e.g. deploy/demo.yaml")->required();
  cli.add_option("--report", report_dir, "Write the report (CSV, summary, PNG plots) into this folder");
  cli.add_flag("--quiet", quiet, "No live progress line (events and the report are still printed)");
  cli.add_option("--log-level", log_level, "uwb_launch's own log: trace, debug, info, warn, error or off")
      ->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  try {
    uwb::app::setup_logging(kProgram, log_level);
  } catch (const std::exception& e) {
    uwb::app::fail(kProgram, e.what());
  }
  // A run folder of this launch for $run_dir in the file (emulated device ports, ground truth)
  // and the logs, unless the caller chose one: two launches never share a device path.
  choose_run_dir();
  const uwb::config::Deployment deployment = uwb::app::load_deployment_or_exit(kProgram, file);
  const std::string bin_dir = fs::canonical("/proc/self/exe").parent_path().string();
  uwb::launch::LaunchPlan plan;
  try {
    plan = uwb::launch::make_launch_plan(deployment, bin_dir);
  } catch (const uwb::config::ConfigError& e) {
    uwb::app::fail(kProgram, e.what());
  }
  const SimFacts sim = sim_facts(deployment);
  const uwb::launch::AnalysisSetup setup = analysis_setup(deployment);
  uwb::app::install_signal_handlers();

  const bool report = !report_dir.empty();
  std::string log_dir;
  if (report) {
    log_dir = (fs::absolute(report_dir) / "logs").string();
  } else {
    log_dir = deployment.run_dir + "/logs";
  }
  Terminal term(quiet);
  term.event(fmt::format("{} on domain {}: {} processes, logs in {}", deployment.file.string(), plan.domain_id,
                         plan.processes.size(), log_dir));

  bool sim_in_plan = false;
  for (const auto& p : plan.processes) sim_in_plan = sim_in_plan || p.ends_launch;
  if (sim_in_plan && !sim.ground_truth.empty()) {
    std::error_code ec;
    fs::remove(sim.ground_truth, ec);  // a previous run's: the new one is written from scratch
  }

  std::unique_ptr<uwb::launch::DemoMonitor> monitor;
  if (report || !quiet) {
    try {
      monitor = std::make_unique<uwb::launch::DemoMonitor>(deployment);
    } catch (const std::exception& e) {
      term.event(std::string("the demo monitor could not join the domain, no report: ") + e.what());
    }
  }
  uwb::launch::GroundTruthLog truth(sim.ground_truth);

  std::unique_ptr<uwb::launch::Supervisor> supervisor;
  try {
    supervisor = std::make_unique<uwb::launch::Supervisor>(plan, log_dir, [&](const std::string& s) { term.event(s); });
  } catch (const std::exception& e) {
    uwb::app::fail(kProgram, e.what());
  }
  const auto started = Clock::now();
  auto next_view = started;
  auto steps_done = [&]() -> uint64_t { return truth.steps().empty() ? 0 : truth.steps().back().second; };
  while (!supervisor->finished() && uwb::app::sleep_unless_stopped(std::chrono::milliseconds(100))) {
    supervisor->poll();
    if (Clock::now() >= next_view) {
      next_view += std::chrono::milliseconds(500);
      if (!sim.ground_truth.empty()) truth.refresh();
      if (monitor) {
        term.progress(uwb::launch::progress_line(setup, truth, monitor->snapshot(),
                                                 {steps_done(), sim.steps, supervisor->total_restarts()}));
      }
    }
  }
  if (uwb::app::stop_requested()) term.event("stop requested: stopping every process");
  supervisor->stop_all();
  const double duration = std::chrono::duration<double>(Clock::now() - started).count();
  term.clear();

  if (monitor) {
    if (!sim.ground_truth.empty()) truth.refresh();
    const uwb::launch::MonitorLog log = monitor->snapshot();
    monitor.reset();
    uwb::launch::RunFacts facts;
    facts.steps_done = steps_done();
    facts.steps_planned = sim.steps;
    facts.restarts = supervisor->total_restarts();
    facts.duration_s = duration;
    for (const auto& c : supervisor->children())
      if (c.restarts > 0)
        facts.restarts_detail += (facts.restarts_detail.empty() ? "" : ", ") + c.spec.name + " " + std::to_string(c.restarts);
    const uwb::launch::Analysis analysis = uwb::launch::analyse(setup, truth, log);
    std::printf("\n%s", uwb::launch::summary_table(setup, analysis, facts).c_str());
    if (sim.ground_truth.empty()) std::printf("(no sim.ground_truth in %s: no errors against truth)\n", file.c_str());
    if (report) {
      try {
        uwb::launch::write_report_files(report_dir, setup, truth, log, analysis, facts);
        std::printf("report: %s (CSV files, summary.txt)\n", fs::absolute(report_dir).string().c_str());
        const std::string why = uwb::launch::run_plot_script(plot_script(), report_dir);
        if (why.empty())
          std::printf("plots: %s/*.png\n", fs::absolute(report_dir).string().c_str());
        else
          std::printf("uwb_launch: NO PLOTS: %s; the CSV files and the table above are complete\n", why.c_str());
      } catch (const std::exception& e) {
        std::printf("uwb_launch: the report could not be written: %s\n", e.what());
        std::fflush(stdout);
        return 1;
      }
    }
  }
  std::fflush(stdout);
  return supervisor->exit_code();
}
