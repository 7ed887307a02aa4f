#include "scale_report.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace uwb::bench {

namespace {

std::ofstream open_out(const std::string& file) {
  std::ofstream f(file);
  if (!f) throw std::runtime_error("cannot write " + file);
  return f;
}

}  // namespace

ProcessSummary summarize(const std::string& name, const std::vector<Sample>& samples, std::size_t index,
                         double begin_s, double end_s) {
  ProcessSummary p;
  p.name = name;
  const Sample* first = nullptr;
  const Sample* last = nullptr;
  double n = 0, st = 0, sr = 0, stt = 0, str = 0;
  for (const Sample& s : samples) {
    if (s.t_s < begin_s || s.t_s > end_s || index >= s.usage.size() || !s.usage[index]) continue;
    const ProcUsage& u = *s.usage[index];
    if (first == nullptr) first = &s;
    last = &s;
    p.rss_max_mib = std::max(p.rss_max_mib, u.rss_mib);
    const double t = s.t_s / 60.0;
    n += 1;
    st += t;
    sr += u.rss_mib;
    stt += t * t;
    str += t * u.rss_mib;
  }
  if (first == nullptr) return p;
  p.rss_start_mib = first->usage[index]->rss_mib;
  p.rss_end_mib = last->usage[index]->rss_mib;
  p.cpu_s = last->usage[index]->cpu_s - first->usage[index]->cpu_s;
  if (last->t_s > first->t_s) p.cpu_percent = 100.0 * p.cpu_s / (last->t_s - first->t_s);
  const double den = n * stt - st * st;
  if (n >= 2 && den > 0) p.rss_slope_mib_per_min = (n * str - st * sr) / den;
  return p;
}

void write_json(const ScaleResult& r, const std::string& file) {
  nlohmann::json j;
  j["command"] = r.command;
  j["started_utc"] = r.started_utc;
  j["config"] = {{"anchors", r.anchors},     {"tags", r.tags},
                 {"rate_hz", r.rate_hz},     {"duration_s", r.duration_s},
                 {"bridges", r.bridges},     {"devices_per_bridge", r.devices_per_bridge},
                 {"pans_max_anchors", r.max_anchors}, {"reader_depth", r.reader_depth}};
  j["machine"] = {{"cores", r.cores}, {"load_average_start", r.load_average_start},
                  {"load_average_end", r.load_average_end}};
  j["shards"] = r.shards;
  j["startup_s"] = r.startup_s;
  j["tags_up"] = r.tags_up;
  j["fixes_due"] = r.fixes_due;
  j["fixes_delivered"] = r.fixes_delivered;
  j["delivered_ratio"] = r.delivered_ratio;
  j["fixes_missing_from_gaps"] = r.fixes_missing_gaps;
  j["fixes_repeated"] = r.fixes_repeated;
  if (r.kill_shard >= 0)
    j["takeover"] = {{"shard", r.kill_shard}, {"killed_at_s", r.killed_at_s}, {"restarted_at_s", r.restarted_at_s},
                     {"returned_at_s", r.returned_at_s},
                     {"missing_in_windows", r.fixes_missing_in_takeover},
                     {"repeated_in_windows", r.fixes_repeated_in_takeover}};
  if (r.kill_shard >= 0) {
    nlohmann::json windows = nlohmann::json::array();
    for (std::size_t i = 0; i < r.takeover_windows.size(); ++i)
      windows.push_back({{"cause", i == 0 ? "kill" : "hand-back"}, {"missing", r.takeover_windows[i].first},
                         {"repeated", r.takeover_windows[i].second}});
    j["takeover"]["windows"] = windows;
  }
  j["per_tag"] = {{"due", r.per_tag_due}, {"min", r.per_tag_min}, {"min_ratio", r.per_tag_min_ratio},
                  {"tags_short", r.tags_short}};
  j["latency_ms"] = {{"n", r.latency.n}, {"p50", r.latency.p50_ms}, {"p99", r.latency.p99_ms},
                     {"max", r.latency.max_ms}, {"mean", r.latency.mean_ms}};
  nlohmann::json procs = nlohmann::json::array();
  for (const ProcessSummary& p : r.processes)
    procs.push_back({{"name", p.name},
                     {"cpu_percent", p.cpu_percent},
                     {"cpu_s", p.cpu_s},
                     {"fixes", p.fixes},
                     {"rss_start_mib", p.rss_start_mib},
                     {"rss_end_mib", p.rss_end_mib},
                     {"rss_max_mib", p.rss_max_mib},
                     {"rss_slope_mib_per_min", p.rss_slope_mib_per_min}});
  j["processes"] = procs;
  j["plot"] = r.plot_file;
  open_out(file) << j.dump(2) << "\n";
}

static double shards_cpu_s(const ScaleResult& r) {
  double s = 0;
  for (const ProcessSummary& p : r.processes)
    if (p.name.rfind("uwb_localizer", 0) == 0) s += p.cpu_s;
  return s;
}

void write_markdown(const ScaleResult& r, const std::string& file) {
  std::ofstream f = open_out(file);
  f << fmt::format("## Scale: {} anchors, {} tags at {:g} Hz for {:g} s\n\n", r.anchors, r.tags, r.rate_hz,
                   r.duration_s);
  f << (r.netns ? "Real processes on several emulated hosts (network namespaces; `uwb_sim` and the bridges on one, "
                  "each shard on its own, the benchmark on another): `uwb_sim`"
                : "Real processes over loopback DDS: `uwb_sim`")
    << " emulates the tags (Decawave PANS, shell `lec` stream; each "
       "tag ranges to its nearest "
    << r.max_anchors << " anchors), " << r.bridges << " `uwb_bridge` processes of up to " << r.devices_per_bridge
    << " devices each, "
    << (r.shards == 1 ? std::string("one `uwb_localizer`") : fmt::format("{} `uwb_localizer` shards", r.shards))
    << "; the benchmark publishes the anchor map and subscribes to "
       "`/uwb/tags` (reliable, keep last "
    << r.reader_depth
    << ": the contract profile's 100 samples last 10 ms at 10 000 fixes/s). CPU and resident memory are read "
       "from `/proc` once a second.\n\n";
  f << "```\n" << r.command << "\n```\n\n";
  f << fmt::format("Run {} UTC on {} cores (load average {:.2f} at the start, {:.2f} at the end; other work "
                   "shares the machine unless the load stays near the pipeline's own).\n\n",
                   r.started_utc, r.cores, r.load_average_start, r.load_average_end);
  f << "| measure | value |\n|---|---|\n";
  f << fmt::format("| pipeline up (launch -> every tag has a fix) | {:.1f} s ({} of {} tags) |\n", r.startup_s,
                   r.tags_up, r.tags);
  f << fmt::format("| fixes due (tags x rate x window) | {} |\n", r.fixes_due);
  f << fmt::format("| fixes delivered (stamped in the window) | {} |\n", r.fixes_delivered);
  f << fmt::format("| **delivered / due** (goal 1.0) | **{:.4f}** |\n", r.delivered_ratio);
  f << fmt::format("| per tag: fewest delivered / due | {} / {} ({:.4f}) |\n", r.per_tag_min, r.per_tag_due,
                   r.per_tag_min_ratio);
  f << fmt::format("| tags short of due (by more than 1) | {} |\n", r.tags_short);
  f << fmt::format("| fixes missing from stamp gaps (> 1.5 periods) | {} |\n", r.fixes_missing_gaps);
  f << fmt::format("| updates fixed twice | {} |\n", r.fixes_repeated);
  if (r.kill_shard >= 0)
    f << fmt::format("| shard {} killed (-9) at {:.2f} s, started again at {:.2f} s, back (its first word on "
                     "/uwb/localizer/shards) at {:.2f} s: in the takeover windows after the kill and after it was "
                     "back, missing / fixed twice | {} / {} |\n",
                     r.kill_shard, r.killed_at_s, r.restarted_at_s, r.returned_at_s, r.fixes_missing_in_takeover,
                     r.fixes_repeated_in_takeover);
  f << fmt::format("| latency bridge read -> fix received, p50 / p99 / max | {:.2f} / {:.2f} / {:.1f} ms |\n",
                   r.latency.p50_ms, r.latency.p99_ms, r.latency.max_ms);
  if (r.kill_shard >= 0)
    f << fmt::format("| all shards' CPU per fix delivered (shard {}'s first process until the kill; the restarted one "
                     "is not sampled) | {:.1f} µs |\n",
                     r.kill_shard, 1e6 * shards_cpu_s(r) / static_cast<double>(r.fixes_delivered));
  for (const ProcessSummary& p : r.processes)
    if (p.fixes > 0)
      f << fmt::format("| **{} CPU per fix delivered** | **{:.1f} µs** ({} fixes) |\n", p.name, 1e6 * p.cpu_s / p.fixes,
                       p.fixes);
  f << "\n";
  f << "| process | CPU % of one core | RSS start MiB | RSS end MiB | RSS max MiB | RSS slope MiB/min |\n"
       "|---|---:|---:|---:|---:|---:|\n";
  double cpu = 0, rss = 0;
  for (const ProcessSummary& p : r.processes) {
    f << fmt::format("| {} | {:.1f} | {:.1f} | {:.1f} | {:.1f} | {:+.3f} |\n", p.name, p.cpu_percent,
                     p.rss_start_mib, p.rss_end_mib, p.rss_max_mib, p.rss_slope_mib_per_min);
    cpu += p.cpu_percent;
    rss += p.rss_end_mib;
  }
  f << fmt::format("| **all** | **{:.1f}** | | **{:.1f}** | | |\n\n", cpu, rss);
  if (!r.plot_file.empty())
    f << "![Resident memory and CPU per process over the run](" << r.plot_file << ")\n\n";
}

void write_series_csv(const std::vector<Sample>& samples, const std::vector<std::string>& names, double begin_s,
                      double end_s, const std::string& file) {
  std::ofstream f = open_out(file);
  f << "t_s,in_window";
  for (const std::string& n : names) f << ",rss_mib:" << n;
  for (const std::string& n : names) f << ",cpu_percent:" << n;
  f << "\n";
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const Sample& s = samples[k];
    f << fmt::format("{:.3f},{}", s.t_s, s.t_s >= begin_s && s.t_s <= end_s ? 1 : 0);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (i < s.usage.size() && s.usage[i]) f << fmt::format(",{:.2f}", s.usage[i]->rss_mib);
      else f << ",";
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      const bool both = k > 0 && i < s.usage.size() && s.usage[i] && i < samples[k - 1].usage.size() &&
                        samples[k - 1].usage[i] && s.t_s > samples[k - 1].t_s;
      if (both)
        f << fmt::format(",{:.1f}", 100.0 * (s.usage[i]->cpu_s - samples[k - 1].usage[i]->cpu_s) /
                                        (s.t_s - samples[k - 1].t_s));
      else f << ",";
    }
    f << "\n";
  }
}

}  // namespace uwb::bench
