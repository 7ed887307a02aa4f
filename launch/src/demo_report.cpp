#include "uwb/launch/demo_report.hpp"

#include "uwb/dds/status_text.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace uwb::launch {
namespace {

namespace fs = std::filesystem;

class Csv {
 public:
  Csv(const std::string& dir, const std::string& name, const std::string& header) : path_(dir + "/" + name) {
    out_.open(path_);
    if (!out_) throw std::runtime_error("cannot write " + path_);
    out_ << header << '\n';
  }
  ~Csv() noexcept(false) {
    out_.flush();
    if (!out_ && std::uncaught_exceptions() == 0) throw std::runtime_error("write to " + path_ + " failed");
  }
  std::ofstream& out() { return out_; }

 private:
  std::string path_;
  std::ofstream out_;
};

std::string opt(const std::optional<double>& v, const char* f = "{:.3f}") {
  return v ? fmt::format(fmt::runtime(f), *v) : std::string();
}
std::string stat_cell(const Stats& s) { return s.n ? fmt::format("{:.3f} / {:.3f}", s.mean, s.p95) : "-"; }
std::string stat_csv(const Stats& s) {
  return s.n ? fmt::format("{:.4f},{:.4f},{}", s.mean, s.p95, s.n) : ",,0";
}
const char* kind_name(EntityKind k) { return k == EntityKind::Anchor ? "anchor" : "tag"; }

}  // namespace

void write_report_files(const std::string& dir, const AnalysisSetup& setup, const GroundTruthLog& truth,
                        const MonitorLog& log, const Analysis& a, const RunFacts& facts) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir + ": " + ec.message());
  {
    Csv c(dir, "anchor_maps.csv",
          "calibration_id,request_id,map_time,truth_time,anchor,x,y,z,sigma_x,sigma_y,sigma_z,truth_x,truth_y,truth_z,"
          "error,counted,world_x,world_y,world_z");
    for (const auto& m : a.maps) {
      const auto frame = truth_frame(setup, truth, m.truth_time);
      for (const auto& e : m.anchors) {
        const Eigen::Vector3d w = frame ? frame->to_world(e.estimate) : e.estimate;
        c.out() << fmt::format("{},{},{:.6f},{:.6f},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{},"
                               "{:.4f},{:.4f},{:.4f}\n",
                               m.map.calibration_id, m.map.request_id, m.map.stamp, m.truth_time, e.id, e.estimate.x(),
                               e.estimate.y(), e.estimate.z(), e.sigma.x(), e.sigma.y(), e.sigma.z(), e.truth_map.x(),
                               e.truth_map.y(), e.truth_map.z(), e.error, e.counted ? 1 : 0, w.x(), w.y(), w.z());
      }
    }
  }
  {
    Csv c(dir, "anchor_drift.csv", "time,step,calibration_id,anchor,error");
    for (const auto& d : a.drift)
      c.out() << fmt::format("{:.6f},{},{},{},{:.4f}\n", d.time, d.step, d.calibration_id, d.anchor, d.error);
  }
  {
    Csv c(dir, "tag_fixes.csv",
          "time,tag,calibration_id,anchors_used,residual_rms,x,y,z,truth_x,truth_y,truth_z,error,world_x,world_y,world_z");
    for (const auto& f : a.fixes)
      c.out() << fmt::format("{:.6f},{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f}\n",
                             f.fix.stamp, f.fix.tag, f.fix.calibration_id, f.fix.anchors_used, f.fix.residual_rms,
                             f.fix.position.x(), f.fix.position.y(), f.fix.position.z(), f.truth_map.x(),
                             f.truth_map.y(), f.truth_map.z(), f.error, f.estimate_world.x(), f.estimate_world.y(),
                             f.estimate_world.z());
  }
  {
    Csv c(dir, "truth.csv", "time,step,kind,id,x,y,z,map_x,map_y,map_z");
    for (const auto& [key, series] : truth.series())
      for (const auto& s : series) {
        const auto frame = truth_frame(setup, truth, s.time);
        const Eigen::Vector3d m = frame ? frame->to_map(s.position) : s.position;
        c.out() << fmt::format("{:.6f},{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f}\n", s.time, s.step,
                               kind_name(key.first), key.second, s.position.x(), s.position.y(), s.position.z(), m.x(),
                               m.y(), m.z());
      }
  }
  {
    Csv c(dir, "calibrations.csv",
          "index,calibration_id,request_id,start_time,map_time,latency_s,anchor_before_mean,anchor_before_p95,"
          "anchor_before_n,anchor_after_mean,anchor_after_p95,anchor_after_n,tag_before_mean,tag_before_p95,"
          "tag_before_n,tag_after_mean,tag_after_p95,tag_after_n");
    for (const auto& r : a.calibrations)
      c.out() << fmt::format("{},{},{},{},{:.6f},{},{},{},{},{}\n", r.index, r.calibration_id, r.request_id,
                             opt(r.start_time, "{:.6f}"), r.map_time, opt(r.latency_s, "{:.4f}"),
                             stat_csv(r.anchor_before), stat_csv(r.anchor_after), stat_csv(r.tag_before),
                             stat_csv(r.tag_after));
  }
  {
    Csv c(dir, "status.csv", "time,request_id,state,progress,message");
    for (const auto& s : log.statuses) {
      std::string m = s.message;
      for (char& ch : m)
        if (ch == ',' || ch == '\n' || ch == '"') ch = ' ';
      c.out() << fmt::format("{:.6f},{},{},{:.3f},{}\n", s.stamp, s.request_id, dds::calibration_state_name(s.state), s.progress, m);
    }
  }
  {
    Csv c(dir, "summary.csv", "metric,value");
    auto put = [&](const std::string& k, const std::string& v) { c.out() << k << ',' << v << '\n'; };
    put("steps_done", std::to_string(facts.steps_done));
    put("steps_planned", std::to_string(facts.steps_planned));
    put("duration_s", fmt::format("{:.2f}", facts.duration_s));
    put("calibrations", std::to_string(a.maps.size()));
    put("failed_statuses", std::to_string(a.failed_calibrations));
    put("anchor_error_mean_m", a.anchors_all.n ? fmt::format("{:.4f}", a.anchors_all.mean) : "");
    put("anchor_error_p95_m", a.anchors_all.n ? fmt::format("{:.4f}", a.anchors_all.p95) : "");
    put("anchor_error_rms_m", a.anchors_all.n ? fmt::format("{:.4f}", a.anchors_all.rms) : "");
    put("anchor_errors", std::to_string(a.anchors_all.n));
    put("tag_error_mean_m", a.tags_all.n ? fmt::format("{:.4f}", a.tags_all.mean) : "");
    put("tag_error_p95_m", a.tags_all.n ? fmt::format("{:.4f}", a.tags_all.p95) : "");
    put("tag_error_rms_m", a.tags_all.n ? fmt::format("{:.4f}", a.tags_all.rms) : "");
    put("tag_fixes", std::to_string(log.fixes.size()));
    put("fixes_per_second", fmt::format("{:.2f}", a.fixes_per_second));
    put("restarts", std::to_string(facts.restarts));
    put("anchor_dimensions", std::to_string(setup.dimensions));
    put("tag_dimensions", std::to_string(setup.tag_dimensions));
    put("frame", setup.fixed_frame ? "fixed anchors (world)" : "gauge of the true anchors at each instant");
  }
  std::ofstream(dir + "/summary.txt") << summary_table(setup, a, facts);
}

std::string summary_table(const AnalysisSetup& setup, const Analysis& a, const RunFacts& facts) {
  std::ostringstream o;
  const char* err = setup.dimensions == 2 ? "horizontal" : "3-D";
  o << fmt::format("uwb_launch demo report: {} of {} steps in {:.1f} s, {} calibrations, {} FAILED statuses, {} restarts{}\n",
                   facts.steps_done, facts.steps_planned, facts.duration_s, a.maps.size(), a.failed_calibrations,
                   facts.restarts, facts.restarts_detail.empty() ? "" : " (" + facts.restarts_detail + ")");
  o << fmt::format("errors in metres, mean / p95, {} error in the map frame ({})\n", err,
                   setup.fixed_frame ? "the fixed anchors' frame"
                                     : "the paper's gauge computed from the true anchors at each instant");
  o << fmt::format("{:>3} {:>6} {:>7} {:>9} | {:>15} {:>15} | {:>15} {:>15} {:>6}\n", "#", "map id", "request",
                   "latency s", "anchors before", "anchors after", "tags before", "tags after", "fixes");
  for (const auto& r : a.calibrations)
    o << fmt::format("{:>3} {:>6} {:>7} {:>9} | {:>15} {:>15} | {:>15} {:>15} {:>6}\n", r.index, r.calibration_id,
                     r.request_id, r.latency_s ? fmt::format("{:.3f}", *r.latency_s) : "-", stat_cell(r.anchor_before),
                     stat_cell(r.anchor_after), stat_cell(r.tag_before), stat_cell(r.tag_after), r.tag_after.n);
  if (a.calibrations.empty()) o << "    (no anchor map was received)\n";
  std::vector<double> latencies;
  for (const auto& r : a.calibrations)
    if (r.latency_s) latencies.push_back(*r.latency_s);
  const Stats lat = stats_of(latencies);
  o << fmt::format("all maps: anchors {} (rms {:.3f}, n {}) | all fixes: tags {} (rms {:.3f}, n {}) | "
                   "{:.1f} fixes/s | latency START->map {}\n",
                   stat_cell(a.anchors_all), a.anchors_all.rms, a.anchors_all.n, stat_cell(a.tags_all), a.tags_all.rms,
                   a.tags_all.n, a.fixes_per_second,
                   lat.n ? fmt::format("mean {:.3f} s, p95 {:.3f} s", lat.mean, lat.p95) : std::string("-"));
  return o.str();
}

std::string run_plot_script(const std::string& script, const std::string& dir) {
  const std::string python = "/usr/bin/python3";
  if (::access(python.c_str(), X_OK) != 0) return python + " is not installed";
  if (::access(script.c_str(), R_OK) != 0) return "the plot script " + script + " is missing";
  const pid_t pid = ::fork();
  if (pid < 0) return std::string("fork: ") + std::strerror(errno);
  if (pid == 0) {
    std::vector<std::string> args{python, script, dir};
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    ::execv(python.c_str(), argv.data());
    ::_exit(127);
  }
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(st) && WEXITSTATUS(st) == 0) return "";
  if (WIFEXITED(st) && WEXITSTATUS(st) == 3) return "matplotlib is not installed for " + python + " (apt-get install python3-matplotlib)";
  return "the plot script failed (" + std::string(WIFEXITED(st) ? "exit " + std::to_string(WEXITSTATUS(st)) : "signal") + ")";
}

}  // namespace uwb::launch
