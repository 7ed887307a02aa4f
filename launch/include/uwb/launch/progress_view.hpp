// The live progress line of uwb_launch: steps, calibration state with a bar, current errors.
#pragma once

#include <string>

#include "uwb/launch/demo_analysis.hpp"

namespace uwb::launch {


struct ProgressFacts {
  uint64_t steps_done = 0, steps_planned = 0;  // steps_planned 0 = unknown
  int restarts = 0;
};

// One line, no newline.
std::string progress_line(const AnalysisSetup& setup, const GroundTruthLog& truth, const MonitorLog& log,
                          const ProgressFacts& facts);

}  // namespace uwb::launch
