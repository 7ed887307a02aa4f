// The end-of-run report: CSV files of everything the table and the plots come from, the summary
// table (also saved as summary.txt), and the plots by scripts/plot_demo.py.
#pragma once

#include <string>

#include "uwb/launch/demo_analysis.hpp"

namespace uwb::launch {

struct RunFacts {
  uint64_t steps_done = 0, steps_planned = 0;
  int restarts = 0;
  double duration_s = 0;
  std::string restarts_detail;  // "uwb_bridge_tags 1, ..." or empty
};

// Writes into `dir` (created): anchor_maps.csv, anchor_drift.csv, tag_fixes.csv, truth.csv,
// calibrations.csv, status.csv, summary.csv, summary.txt. Throws std::runtime_error on I/O failure.
void write_report_files(const std::string& dir, const AnalysisSetup& setup, const GroundTruthLog& truth,
                        const MonitorLog& log, const Analysis& analysis, const RunFacts& facts);

// The summary table, as printed on the terminal.
std::string summary_table(const AnalysisSetup& setup, const Analysis& analysis, const RunFacts& facts);

// Runs `/usr/bin/python3 <script> <dir>`; returns "" on success, else the reason plots are missing.
std::string run_plot_script(const std::string& script, const std::string& dir);

}  // namespace uwb::launch
