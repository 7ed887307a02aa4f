// The study over cases and methods, and what it writes: CSV and markdown tables.
#pragma once

#include "method.hpp"
#include "run.hpp"
#include "scenario.hpp"
#include "statistics.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace uwb::study {

struct StudyOptions {
  int runs = 20;
  std::uint64_t seed = 1;
  RunOptions run;
  std::vector<double> trigger_sigmas_m = {0.10, 0.15};
};

struct MethodResult {
  Case scenario = Case::Clean;
  MethodSpec method;
  Distribution anchor;   // per non-origin anchor per step
  Distribution tag;      // per tag per step with a fix
  double anchor_rms_all_m = 0.0;   // RMS over all anchors (as the CRLB's rms_per_anchor)
  double anchor_crlb_m = 0.0;      // RMS of the calibration CRLB at the true geometry
  double tag_crlb_m = 0.0;         // RMS of the tag CRLB with exact anchors
  double calibrations_per_minute = 0.0;  // rounds measured (successful or refused) per minute
  std::map<std::string, long> refusal_reasons;
  long failed_calibrations = 0;
  double fix_rate = 0.0;
  std::vector<double> step_tag_error_m;     // mean over runs, per step
  std::vector<double> step_anchor_error_m;  // mean over runs, per step
  std::vector<double> tag_errors_m;         // every sample (for the CDF plot)
};

std::vector<MethodSpec> study_methods(const StudyOptions& options);

// Runs every case x method x run. Run r of every method uses seed derive_seed(seed, r), so all
// methods see the same trajectories.
std::vector<MethodResult> run_study(const StudyOptions& options);

// Writes summary.csv, timeseries.csv, tag_errors.csv and tables.md into `dir` (created).
// Throws std::runtime_error when a file cannot be written.
void write_outputs(const std::vector<MethodResult>& results, const StudyOptions& options,
                   const std::filesystem::path& dir);

// The markdown tables and the findings computed from them.
std::string markdown_tables(const std::vector<MethodResult>& results, const StudyOptions& options);

}  // namespace uwb::study
