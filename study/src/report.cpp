#include "report.hpp"

#include <uwb/sim/world.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace uwb::study {

namespace {

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::ofstream open_out(const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  return out;
}

const MethodResult* find(const std::vector<MethodResult>& rs, Case c, Method m) {
  for (const auto& r : rs)
    if (r.scenario == c && r.method.method == m && !r.method.retry_on_refusal) return &r;
  return nullptr;
}

std::string percent_change(double from, double to) {
  return fmt("%+.0f %%", 100.0 * (to - from) / from);
}

}  // namespace

std::vector<MethodSpec> study_methods(const StudyOptions& options) {
  std::vector<MethodSpec> m = {{Method::Paper, 0.0, false}, {Method::Robust, 0.0, false},
                               {Method::Robust, 0.0, true}, {Method::None, 0.0, false}};
  for (double s : options.trigger_sigmas_m) m.push_back({Method::Odometry, s, false});
  return m;
}

std::vector<MethodResult> run_study(const StudyOptions& options) {
  std::vector<MethodResult> results;
  for (Case c : {Case::Clean, Case::Realistic}) {
    for (const MethodSpec& spec : study_methods(options)) {
      Samples all;
      std::vector<double> step_tag(static_cast<std::size_t>(options.run.steps), 0.0);
      std::vector<double> step_anchor(step_tag.size(), 0.0);
      std::vector<int> tag_n(step_tag.size(), 0), anchor_n(step_tag.size(), 0);
      for (int r = 0; r < options.runs; ++r) {
        const Samples s = run_method(c, spec, sim::derive_seed(options.seed, static_cast<std::uint64_t>(r)), options.run);
        for (std::size_t t = 0; t < step_tag.size() && t < s.step_tag_error_m.size(); ++t) {
          if (!std::isnan(s.step_tag_error_m[t])) {
            step_tag[t] += s.step_tag_error_m[t];
            ++tag_n[t];
          }
          if (!std::isnan(s.step_anchor_error_m[t])) {
            step_anchor[t] += s.step_anchor_error_m[t];
            ++anchor_n[t];
          }
        }
        all.append(s);
      }
      MethodResult res;
      res.scenario = c;
      res.method = spec;
      res.anchor = summarize(all.anchor_error_m);
      res.tag = summarize(all.tag_error_m);
      res.anchor_rms_all_m = root_mean(all.anchor_sq_all);
      res.anchor_crlb_m = root_mean(all.anchor_crlb_m2);
      res.tag_crlb_m = root_mean(all.tag_crlb_m2);
      res.calibrations_per_minute = all.simulated_s > 0 ? 60.0 * static_cast<double>(all.calibrations + all.failed_calibrations) / all.simulated_s : 0.0;
      res.failed_calibrations = all.failed_calibrations;
      res.refusal_reasons = all.refusal_reasons;
      const long attempts = all.fixes + all.fix_failures;
      res.fix_rate = attempts ? static_cast<double>(all.fixes) / static_cast<double>(attempts) : 0.0;
      for (std::size_t t = 0; t < step_tag.size(); ++t) {
        step_tag[t] = tag_n[t] ? step_tag[t] / tag_n[t] : std::nan("");
        step_anchor[t] = anchor_n[t] ? step_anchor[t] / anchor_n[t] : std::nan("");
      }
      res.step_tag_error_m = std::move(step_tag);
      res.step_anchor_error_m = std::move(step_anchor);
      res.tag_errors_m = std::move(all.tag_error_m);
      results.push_back(std::move(res));
    }
  }
  return results;
}

std::string markdown_tables(const std::vector<MethodResult>& results, const StudyOptions& options) {
  std::ostringstream md;
  for (Case c : {Case::Clean, Case::Realistic}) {
    md << "### " << (c == Case::Clean ? "Clean line of sight" : "Realistic DWM1001 ranges (the dwm1001 model: device offsets, pair errors, NLOS pairs, dropouts)")
       << "\n\n"
       << "| method | anchor mean | anchor p50 | anchor p95 | anchor RMS / CRLB | tag mean | tag p50 | tag p95 | "
          "tag RMS / CRLB | fixes | calibrations/min | refused |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : results) {
      if (r.scenario != c) continue;
      md << "| " << r.method.label() << " | " << fmt("%.3f", r.anchor.mean) << " | " << fmt("%.3f", r.anchor.p50)
         << " | " << fmt("%.3f", r.anchor.p95) << " | " << fmt("%.3f", r.anchor_rms_all_m) << " / "
         << fmt("%.3f", r.anchor_crlb_m) << " | " << fmt("%.3f", r.tag.mean) << " | " << fmt("%.3f", r.tag.p50)
         << " | " << fmt("%.3f", r.tag.p95) << " | " << fmt("%.3f", r.tag.rms) << " / " << fmt("%.3f", r.tag_crlb_m)
         << " | " << fmt("%.1f %%", 100.0 * r.fix_rate) << " | " << fmt("%.1f", r.calibrations_per_minute) << " | "
         << r.failed_calibrations << " |\n";
    }
    md << "\n";
  }
  md << "Errors in metres (xy). " << options.runs << " runs x " << options.run.steps << " steps of " << kStepSeconds
     << " s per method and case; the same " << options.runs << " seeded worlds for every method.\n\n";

  md << "Calibrations/min counts every round measured (solved or refused: both cost a round); "
        "refused = rounds the calibrator refused (the previous map stays in use). Refusal reasons:\n\n";
  for (const auto& r : results)
    for (const auto& [why, count] : r.refusal_reasons)
      md << "- " << to_string(r.scenario) << ", " << r.method.label() << ": " << count << " x \"" << why << "\"\n";
  md << "\n### Findings (computed from the tables above)\n\n";
  for (Case c : {Case::Clean, Case::Realistic}) {
    const MethodResult* paper = find(results, c, Method::Paper);
    const MethodResult* robust = find(results, c, Method::Robust);
    const MethodResult* none = find(results, c, Method::None);
    if (!paper || !robust || !none) continue;
    md << "- **" << to_string(c) << "**: tag mean error robust " << fmt("%.3f", robust->tag.mean) << " m vs paper "
       << fmt("%.3f", paper->tag.mean) << " m (" << percent_change(paper->tag.mean, robust->tag.mean)
       << "), p95 " << fmt("%.3f", robust->tag.p95) << " vs " << fmt("%.3f", paper->tag.p95) << " m ("
       << percent_change(paper->tag.p95, robust->tag.p95) << "); anchor mean " << fmt("%.3f", robust->anchor.mean)
       << " vs " << fmt("%.3f", paper->anchor.mean) << " m (" << percent_change(paper->anchor.mean, robust->anchor.mean)
       << "). No recalibration: tag mean " << fmt("%.3f", none->tag.mean) << " m ("
       << fmt("%.1f", none->tag.mean / robust->tag.mean) << "x robust).";
    for (const auto& r : results) {
      if (r.scenario != c || !r.method.retry_on_refusal) continue;
      md << " " << r.method.label() << ": tag mean " << fmt("%.3f", r.tag.mean) << " m ("
         << percent_change(paper->tag.mean, r.tag.mean) << " vs paper), p95 " << fmt("%.3f", r.tag.p95) << " m, at "
         << fmt("%.1f", r.calibrations_per_minute) << " rounds/min.";
    }
    for (const auto& r : results) {
      if (r.scenario != c || r.method.method != Method::Odometry) continue;
      md << " " << r.method.label() << ": " << fmt("%.1f", r.calibrations_per_minute) << " calibrations/min vs "
         << fmt("%.1f", robust->calibrations_per_minute) << " ("
         << percent_change(robust->calibrations_per_minute, r.calibrations_per_minute) << "), tag mean "
         << fmt("%.3f", r.tag.mean) << " m (" << percent_change(robust->tag.mean, r.tag.mean) << " vs robust).";
    }
    md << "\n";
  }
  return md.str();
}

void write_outputs(const std::vector<MethodResult>& results, const StudyOptions& options,
                   const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  {
    auto out = open_out(dir / "summary.csv");
    out << "case,method,anchor_mean_m,anchor_p50_m,anchor_p95_m,anchor_rms_all_m,anchor_crlb_m,tag_mean_m,tag_p50_m,"
           "tag_p95_m,tag_rms_m,tag_crlb_m,fix_rate,calibrations_per_minute,refused_calibrations\n";
    for (const auto& r : results)
      out << to_string(r.scenario) << ",\"" << r.method.label() << "\"," << r.anchor.mean << ',' << r.anchor.p50 << ','
          << r.anchor.p95 << ',' << r.anchor_rms_all_m << ',' << r.anchor_crlb_m << ',' << r.tag.mean << ','
          << r.tag.p50 << ',' << r.tag.p95 << ',' << r.tag.rms << ',' << r.tag_crlb_m << ',' << r.fix_rate << ','
          << r.calibrations_per_minute << ',' << r.failed_calibrations << '\n';
  }
  {
    auto out = open_out(dir / "timeseries.csv");
    out << "case,method,step,time_s,anchor_error_m,tag_error_m\n";
    for (const auto& r : results)
      for (std::size_t t = 0; t < r.step_tag_error_m.size(); ++t)
        out << to_string(r.scenario) << ",\"" << r.method.label() << "\"," << t << ',' << t * kStepSeconds << ','
            << r.step_anchor_error_m[t] << ',' << r.step_tag_error_m[t] << '\n';
  }
  {
    auto out = open_out(dir / "tag_error_quantiles.csv");
    out << "case,method,quantile,tag_error_m\n";
    for (const auto& r : results) {
      std::vector<double> sorted = r.tag_errors_m;
      std::sort(sorted.begin(), sorted.end());
      for (int q = 0; q <= 200; ++q)
        out << to_string(r.scenario) << ",\"" << r.method.label() << "\"," << q / 200.0 << ','
            << quantile_sorted(sorted, q / 200.0) << '\n';
    }
  }
  auto out = open_out(dir / "tables.md");
  out << markdown_tables(results, options);
}

}  // namespace uwb::study
