// uwb_ctl: the operator's client without ROS 2 — `calibrate`, `echo anchors|tags|ranges|status`,
// and rosbag2 bags: `record`, `play`, `recalibrate`.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "uwb/app/cli.hpp"
#include "uwb/bag/bag_error.hpp"
#include "uwb/config/deployment.hpp"

namespace {

// record, play, recalibrate: a ROS 2 bag (a folder: BAG/BAG_0.db3 and metadata.yaml).
struct BagCommands {
  CLI::App* record = nullptr;
  CLI::App* play = nullptr;
  CLI::App* recalibrate = nullptr;
  uwb::ctl::RecordOptions rec;
  uwb::ctl::PlayOptions pl;
  uwb::ctl::RecalibrateOptions recal;
};

void add_bag_commands(CLI::App& cli, BagCommands& b) {
  b.record = cli.add_subcommand("record", "Record the uwb topics into a ROS 2 bag (sqlite3 storage) until Ctrl-C");
  b.record->add_option("bag", b.rec.bag, "Bag folder to create")->required();
  b.record->add_option("--topics", b.rec.topics, "Topics to record (default: all uwb topics): /uwb/ranges or ranges, "
                                                 "commands, status, anchors, propagated, tags");
  b.record->add_option("--duration", b.rec.duration_s, "Stop after S seconds (0 = at Ctrl-C)")->check(CLI::Range(0.0, 1e7));
  b.play = cli.add_subcommand("play", "Publish a bag's messages at their recorded times and QoS");
  b.play->add_option("bag", b.pl.bag, "Bag folder")->required();
  b.play->add_option("--rate", b.pl.rate, "Time scale (2: twice as fast)")->check(CLI::Range(0.001, 1000.0))->capture_default_str();
  b.play->add_option("--topics", b.pl.topics, "The bag's topics to play (default: all)");
  b.play->add_flag("--loop", b.pl.loop, "Play again from the start until Ctrl-C");
  b.play->add_option("--readers", b.pl.readers, "Readers every topic should have before the first message")
      ->check(CLI::Range(0, 1000))->capture_default_str();
  b.play->add_option("--wait", b.pl.wait_s, "Seconds to wait for them at most (then it plays anyway)")
      ->check(CLI::Range(0.0, 3600.0))->capture_default_str();
  b.recalibrate = cli.add_subcommand("recalibrate", "Solve a bag's calibration rounds offline with --config's "
                                                    "settings (no DDS); print every map and its residual");
  b.recalibrate->add_option("bag", b.recal.bag, "Bag folder")->required();
  b.recalibrate->add_option("--topic", b.recal.topic, "Topic of the rounds")->capture_default_str();
  for (CLI::App* sub : {b.record, b.play, b.recalibrate}) sub->fallthrough();  // --config, --domain after it too
}

int run_bag_command(uwb::ctl::CtlOptions& options, const BagCommands& b) {
  if (b.record->parsed()) return uwb::ctl::run_record(options, b.rec);
  if (b.play->parsed()) return uwb::ctl::run_play(options, b.pl);
  return uwb::ctl::run_recalibrate(options, b.recal);
}

}  // namespace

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
  BagCommands bag;
  add_bag_commands(cli, bag);
  CLI11_PARSE(cli, argc, argv);

  try {
    uwb::app::setup_logging("uwb_ctl", "warn");
  } catch (const std::exception& e) {
    uwb::app::fail("uwb_ctl", e.what());
  }
  uwb::app::install_signal_handlers();
  try {
    if (calibrate->parsed()) return uwb::ctl::run_calibrate(options, cal);
    if (echo_cmd->parsed()) return uwb::ctl::run_echo(options, echo);
    return run_bag_command(options, bag);
  } catch (const uwb::config::ConfigError& e) {
    uwb::app::fail("uwb_ctl", e.what());
  } catch (const uwb::bag::BagError& e) {
    uwb::app::fail("uwb_ctl", e.what());
  } catch (const uwb::ctl::UsageError& e) {
    uwb::app::fail("uwb_ctl", e.what());
  } catch (const std::exception& e) {
    uwb::app::fail("uwb_ctl", e.what(), 1);
  }
}
