// uwb_study: the TIERS 2020 paper's evaluation through the project's calibrator and localizer,
// plus odometry-propagated anchors with an uncertainty-triggered recalibration.
#include "report.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  uwb::study::StudyOptions options;
  std::string out = "docs/results";
  bool quick = false;
  CLI::App app{"uwb_study: paper / robust / no recalibration / robust+odometry, offline"};
  app.add_option("--runs", options.runs, "runs per method and case")->check(CLI::PositiveNumber);
  app.add_option("--steps", options.run.steps, "steps per run")->check(CLI::Range(2, 1000000));
  app.add_option("--seed", options.seed, "study seed");
  app.add_option("--out", out, "output folder (CSV, tables.md)");
  app.add_option("--period", options.run.period_steps, "paper/robust recalibration period, steps")
      ->check(CLI::PositiveNumber);
  app.add_option("--trigger-sigma", options.trigger_sigmas_m, "odometry trigger thresholds, metres (one method each)")
      ->check(CLI::PositiveNumber);
  app.add_option("--odometry-sigma", options.run.odometry_sigma_m, "odometry noise per step and axis, metres")
      ->check(CLI::NonNegativeNumber);
  bool no_bias = false;
  app.add_flag("--no-robust-bias", no_bias, "robust calibrations without the site offset estimate");
  app.add_flag("--quick", quick, "3 runs x 100 steps (for tests)");
  CLI11_PARSE(app, argc, argv);
  options.run.robust_estimate_bias = !no_bias;
  if (quick) {
    options.runs = 3;
    options.run.steps = 100;
  }
  try {
    const auto start = std::chrono::steady_clock::now();
    const auto results = uwb::study::run_study(options);
    uwb::study::write_outputs(results, options, out);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << uwb::study::markdown_tables(results, options);
    std::printf("uwb_study: wrote %s in %.1f s\n", out.c_str(), seconds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uwb_study: %s\n", e.what());
    return 1;
  }
  return 0;
}
