// uwb_ctl: the operator's client without ROS 2 — `calibrate` and `echo anchors|tags|ranges|status`.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "uwb/app/cli.hpp"
#include "uwb/config/deployment.hpp"

int main(int argc, char** argv) {
  CLI::App cli(
      "uwb_ctl: operator's client of the uwb-autocal DDS topics (no ROS 2 needed).\n"
      "The domain is --domain, else the --config file's domain_id, else ROS_DOMAIN_ID, else 0.",
      "uwb_ctl");
  uwb::ctl::CtlOptions options;
  cli.add_option("--config", options.config, "Deployment file (YAML): domain_id, network, qos_profiles");
  cli.add_option("--domain", options.domain, "DDS domain id (ROS_DOMAIN_ID)")->check(CLI::Range(0, 232));
  cli.require_subcommand(1);

  uwb::ctl::CalibrateOptions cal;
  auto* calibrate = cli.add_subcommand("calibrate", "Send START, show the progress, print the resulting anchor map "
                                                    "(exit 0 on DONE, 1 on FAILED or timeout)");
  calibrate->add_option("--measurements", cal.measurements, "Measurements per pair (0 = the calibrator's default)")
      ->check(CLI::Range(0, 65535));
  calibrate->add_option("--timeout", cal.timeout_s, "Seconds to wait for DONE or FAILED")
      ->check(CLI::Range(0.1, 86400.0))
      ->capture_default_str();

  uwb::ctl::EchoOptions echo;
  auto* echo_cmd = cli.add_subcommand("echo", "Print samples of a topic, one line each, until Ctrl-C or --count");
  echo_cmd->add_option("topic", echo.topic, "anchors, tags, ranges or status")
      ->required()
      ->check(CLI::IsMember({"anchors", "tags", "ranges", "status"}));
  echo_cmd->add_option("--count", echo.count, "Stop after N samples (0 = until Ctrl-C)")->check(CLI::Range(0L, 1000000000L));
  echo_cmd->add_option("--timeout", echo.timeout_s, "With --count: exit 1 if the samples did not come within S seconds")
      ->check(CLI::Range(0.0, 86400.0));
  CLI11_PARSE(cli, argc, argv);

  try {
    uwb::app::setup_logging("uwb_ctl", "warn");
  } catch (const std::exception& e) {
    uwb::app::fail("uwb_ctl", e.what());
  }
  uwb::app::install_signal_handlers();
  try {
    if (calibrate->parsed()) return uwb::ctl::run_calibrate(options, cal);
    return uwb::ctl::run_echo(options, echo);
  } catch (const uwb::config::ConfigError& e) {
    uwb::app::fail("uwb_ctl", e.what());
  } catch (const std::exception& e) {
    uwb::app::fail("uwb_ctl", e.what(), 1);
  }
}
