// uwb_ctl's subcommands. Each returns the process exit code.
#pragma once

#include <string>
#include <vector>

#include "ctl_options.hpp"

namespace uwb::ctl {

struct CalibrateOptions {
  int measurements = 0;   // measurements per pair, 0 = the calibrator's default
  double timeout_s = 30;  // from START to DONE/FAILED
};
// Sends START, shows the status as a progress bar, prints the map: 0 on DONE, 1 on FAILED or timeout.
int run_calibrate(CtlOptions& options, const CalibrateOptions& calibrate);

struct EchoOptions {
  std::string topic;      // anchors | tags | ranges | status
  long count = 0;         // 0 = until Ctrl-C
  double timeout_s = 0;   // 0 = none; else exit 1 when fewer than count samples came in time
};
int run_echo(CtlOptions& options, const EchoOptions& echo);

// Bags: rosbag2's sqlite3 storage (uwb/bag). Bag problems throw bag::BagError and bad arguments
// UsageError (exit 2 with one line).
struct RecordOptions {
  std::string bag;                  // the folder to create
  std::vector<std::string> topics;  // ROS 2 names or echo's short names; empty = every uwb topic
  double duration_s = 0;            // 0 = until Ctrl-C
};
// Records until Ctrl-C or the duration: 0, or 1 when writing failed.
int run_record(CtlOptions& options, const RecordOptions& record);

struct PlayOptions {
  std::string bag;
  double rate = 1.0;                // time scale: 2 plays twice as fast
  std::vector<std::string> topics;  // the bag's topics to play; empty = all
  bool loop = false;
  int readers = 1;                  // readers every topic should have before the first message
  double wait_s = 5.0;              // ... waiting at most this long
};
// Publishes the messages at their recorded times (scaled) with their recorded QoS, once or until
// Ctrl-C (--loop): 0, or 1 when a sample could not be sent.
int run_play(CtlOptions& options, const PlayOptions& play);

struct RecalibrateOptions {
  std::string bag;
  std::string topic = "/uwb/ranges";
};
// The bag's rounds through uwb::calibration with the deployment's settings (options.config), no
// DDS: prints every map and its residual. 0 when a round gave a map, 1 when none did.
int run_recalibrate(CtlOptions& options, const RecalibrateOptions& recalibrate);

}  // namespace uwb::ctl
