// uwb_ctl's subcommands. Each returns the process exit code.
#pragma once

#include <string>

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

}  // namespace uwb::ctl
