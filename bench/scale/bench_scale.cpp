// bench_scale: many anchors and tags through the real processes (uwb_sim emulating the PANS tags on
// pseudo-terminals -> uwb_bridge processes -> uwb_localizer -> TagFix received here), with CPU and
// resident memory of every process sampled from /proc once a second.
//
//   bench_scale [--anchors 64] [--tags 1000] [--rate-hz 10] [--duration-s 60] [--devices-per-bridge 50] [--shards 1]
//               [--kill-shard K --kill-at-s 20 --restart-at-s 40] [--devices-netns NS] [--shard-netns NS,NS,...]
//               [--json FILE] [--markdown FILE] [--plot-dir DIR] [--plot-name NAME] [--link-base DIR]
//
// Exit 0 when the run was measured (the goal is reported, not enforced: the machine may be shared),
// 1 when the pipeline could not be set up, 2 on bad options.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <diagnostic_msgs/msg/DiagnosticStatusPubSubTypes.h>
#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>

#include "domains.hpp"
#include "fix_subscriber.hpp"
#include "fix_tally.hpp"
#include "proc_sampler.hpp"
#include "process.hpp"
#include "scale_deployment.hpp"
#include "scale_report.hpp"
#include "uwb/dds/convert.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/tag_shards.hpp"
#include "uwb/dds/writer.hpp"

namespace {
namespace msg = uwb_msgs::msg;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double load_average() {
  double l[1] = {0};
  return ::getloadavg(l, 1) == 1 ? l[0] : 0.0;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M", std::gmtime(&t));
  return b;
}

struct Options {
  uwb::bench::ScaleLayout layout;
  double duration_s = 60;
  int devices_per_bridge = 50;
  double startup_timeout_s = 180;
  std::string json, markdown, plot_dir = "docs/performance", plot_name = "scale_rss.png", link_base = "docs";
  bool keep = false;
  std::string deployment_copy;
  std::string log_level = "warn";
  int reader_depth = 20000;
  std::string qos_profiles;
  // Takeover: kill -9 of shard `kill_shard` at `kill_at_s` into the window, started again at
  // `restart_at_s`; each opens a takeover window of `takeover_s`.
  int kill_shard = -1;
  double kill_at_s = 20, restart_at_s = 40, takeover_s = 1.0;
  // Several hosts: uwb_sim and the bridges run in network namespace `devices_netns`, shard K in
  // shard_netns[K] (`ip netns exec`); empty: here.
  std::string devices_netns;
  std::vector<std::string> shard_netns;
};

// `program args` as it runs in network namespace `ns` (nothing when `ns` is empty).
std::pair<std::string, std::vector<std::string>> in_netns(const std::string& ns, const std::string& program,
                                                          std::vector<std::string> args) {
  if (ns.empty()) return {program, std::move(args)};
  std::vector<std::string> wrapped{"netns", "exec", ns, uwb::test::bin_dir() + "/" + program};
  wrapped.insert(wrapped.end(), args.begin(), args.end());
  return {"/usr/sbin/ip", wrapped};
}

bool all_exist(const std::vector<std::string>& paths) {
  return std::all_of(paths.begin(), paths.end(), [](const std::string& p) { return fs::exists(p); });
}

msg::AnchorMap anchor_map(const uwb::bench::ScaleDeployment& d) {
  msg::AnchorMap m;
  m.header(uwb::dds::make_header("scale"));
  m.calibration_id(1);
  for (std::size_t i = 0; i < d.anchor_ids.size(); ++i) {
    msg::Anchor a;
    a.id(d.anchor_ids[i]);
    a.position(uwb::dds::to_point(d.anchor_positions[i]));
    a.is_fixed(true);
    m.anchors().push_back(a);
  }
  return m;
}

// The processes of the pipeline, stopped together (SIGTERM to all first, then each waited for).
struct Pipeline {
  std::unique_ptr<uwb::test::Process> sim;
  std::vector<std::unique_ptr<uwb::test::Process>> bridges, localizers;
  void stop() {
    for (auto* p : all()) p->signal(SIGTERM);
    for (auto* p : all()) p->stop(5000ms);
  }
  std::vector<uwb::test::Process*> all() {
    std::vector<uwb::test::Process*> out;
    for (auto& l : localizers) out.push_back(l.get());
    for (auto& b : bridges) out.push_back(b.get());
    if (sim) out.push_back(sim.get());
    return out;
  }
};

std::string localizer_name(int shard, int shards) {
  return shards == 1 ? "uwb_localizer" : fmt::format("uwb_localizer shard {}", shard);
}

std::string tail_of(const std::string& s, std::size_t n = 2000) { return s.size() <= n ? s : s.substr(s.size() - n); }

int run(const Options& o, const std::string& command) {
  uwb::test::TempDir dir("bench_scale");
  uwb::bench::ScaleLayout layout = o.layout;
  layout.port_dir = dir.file("dev");
  const uwb::bench::ScaleDeployment dep = uwb::bench::make_scale_deployment(layout);
  const std::string cfg = dir.write("scale.yaml", dep.yaml);
  if (!o.deployment_copy.empty()) std::ofstream(o.deployment_copy) << dep.yaml;
  std::map<std::string, std::string> env{{"ROS_DOMAIN_ID", std::to_string(layout.domain_id)}};
  if (!o.qos_profiles.empty()) env["FASTRTPS_DEFAULT_PROFILES_FILE"] = fs::absolute(o.qos_profiles).string();

  uwb::bench::ScaleResult r;
  r.command = command;
  r.started_utc = utc_now();
  r.anchors = layout.anchors;
  r.tags = layout.tags;
  r.rate_hz = layout.rate_hz;
  r.duration_s = o.duration_s;
  r.devices_per_bridge = o.devices_per_bridge;
  r.max_anchors = layout.max_anchors;
  r.reader_depth = o.reader_depth;
  r.shards = layout.shards;
  r.kill_shard = o.kill_shard;
  r.netns = !o.devices_netns.empty() || !o.shard_netns.empty();
  r.cores = static_cast<int>(std::thread::hardware_concurrency());
  r.load_average_start = load_average();

  const auto launch = std::chrono::steady_clock::now();
  Pipeline pipe;
  auto spawn = [&](const std::string& ns, const std::string& program, std::vector<std::string> args,
                   const std::string& log) {
    auto [exe, argv] = in_netns(ns, program, std::move(args));
    return std::make_unique<uwb::test::Process>(exe, argv, dir.file(log), env);
  };
  int shard_starts = 0;
  auto start_shard = [&](int k) {
    std::vector<std::string> args{"--config", cfg, "--log-level", o.log_level};
    if (layout.shards > 1) args.insert(args.end(), {"--shard", std::to_string(k)});
    const std::string ns = o.shard_netns.empty() ? "" : o.shard_netns[static_cast<std::size_t>(k) % o.shard_netns.size()];
    return spawn(ns, "uwb_localizer", args, fmt::format("localizer{}_{}.log", k, ++shard_starts));
  };
  pipe.sim = spawn(o.devices_netns, "uwb_sim", {"--config", cfg, "--log-level", o.log_level}, "sim.log");
  if (!uwb::test::eventually([&] { return all_exist(dep.tag_ports) || !pipe.sim->running(); }, 60s) ||
      !pipe.sim->running()) {
    std::fprintf(stderr, "bench_scale: uwb_sim did not create the %d ports:\n%s\n", layout.tags,
                 tail_of(pipe.sim->output()).c_str());
    pipe.stop();
    return 1;
  }
  for (std::size_t first = 0; first < dep.tag_ports.size(); first += static_cast<std::size_t>(o.devices_per_bridge)) {
    std::vector<std::string> args{"--config", cfg, "--log-level", o.log_level};
    const std::size_t end = std::min(dep.tag_ports.size(), first + static_cast<std::size_t>(o.devices_per_bridge));
    for (std::size_t i = first; i < end; ++i) {
      args.push_back("--device");
      args.push_back(dep.tag_ports[i]);
    }
    pipe.bridges.push_back(spawn(o.devices_netns, "uwb_bridge", args, fmt::format("bridge{}.log", pipe.bridges.size() + 1)));
  }
  r.bridges = static_cast<int>(pipe.bridges.size());
  for (int k = 0; k < layout.shards; ++k) pipe.localizers.push_back(start_shard(k));

  std::vector<uwb::bench::ProcSampler::Watched> watched{{"uwb_sim", pipe.sim->pid()}};
  for (std::size_t i = 0; i < pipe.bridges.size(); ++i)
    watched.push_back({fmt::format("uwb_bridge {}", i + 1), pipe.bridges[i]->pid()});
  for (int k = 0; k < layout.shards; ++k)
    watched.push_back({localizer_name(k, layout.shards), pipe.localizers[static_cast<std::size_t>(k)]->pid()});
  watched.push_back({"bench_scale (subscriber)", ::getpid()});
  uwb::bench::ProcSampler sampler(watched, 1000ms);

  uwb::bench::FixTally tally(dep.tag_ids, layout.rate_hz);
  uwb::dds::ParticipantOptions po;
  po.domain_id = layout.domain_id;
  po.name = "bench_scale";
  uwb::dds::Participant participant(po);
  uwb::dds::Writer<msg::AnchorMapPubSubType> maps(participant, uwb::dds::kAnchors);
  uwb::bench::FixSubscriber fixes(participant, o.reader_depth, [&](const msg::TagFix& f) {
    tally.add(f.tag(), uwb::dds::to_seconds(f.header().stamp()), unix_now());
  });
  maps.publish(anchor_map(dep));  // transient local: the localizer gets it whenever it matches
  // A restarted shard takes its tags back when it says it is there (it has the map): the second
  // takeover window opens then, not when its process was started (discovery takes ~1 s across
  // hosts, and until then the others serve its tags as before).
  std::atomic<bool> awaiting_return{false};
  std::atomic<double> returned_at{0.0};
  uwb::dds::Reader<diagnostic_msgs::msg::DiagnosticStatusPubSubType> shard_presence(
      participant, uwb::dds::kLocalizerShards, [&](const diagnostic_msgs::msg::DiagnosticStatus& st) {
        if (!awaiting_return.load()) return;
        for (const auto& kv : st.values())
          if (kv.key() == "shard" && kv.value() == std::to_string(o.kill_shard) && awaiting_return.exchange(false)) {
            // It says so before its first fix; updates stamped up to the pipeline's latency before
            // were still in flight: the window opens kInFlight before the word arrived.
            constexpr double kInFlight = 0.1;
            const double now = unix_now();
            tally.add_takeover_window(now - kInFlight, now - kInFlight + o.takeover_s);
            returned_at = now;
          }
      });

  // Up: every tag has delivered a fix (all bridges have opened, entered the shell, started lec).
  std::fprintf(stderr, "bench_scale: %d anchors, %d tags at %g Hz, %d bridges; waiting for every tag's first fix\n",
               layout.anchors, layout.tags, layout.rate_hz, r.bridges);
  auto last_report = std::chrono::steady_clock::now();
  const auto up_deadline =
      launch + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(o.startup_timeout_s));
  bool crashed = false;
  while (tally.tags_seen() < dep.tag_ids.size() && std::chrono::steady_clock::now() < up_deadline) {
    for (auto* p : pipe.all()) crashed = crashed || !p->running();
    if (crashed) break;
    std::this_thread::sleep_for(100ms);
    if (std::chrono::steady_clock::now() - last_report > 10s) {
      last_report = std::chrono::steady_clock::now();
      std::fprintf(stderr, "bench_scale: %zu of %d tags up\n", tally.tags_seen(), layout.tags);
    }
  }
  if (crashed || tally.tags_seen() == 0) {
    std::fprintf(stderr, "bench_scale: the pipeline did not come up (%zu tags had a fix)%s\n", tally.tags_seen(),
                 crashed ? "; a process exited" : "");
    for (auto* p : pipe.all())
      if (!p->running()) std::fprintf(stderr, "--- %s\n%s\n", p->log_file().c_str(), tail_of(p->output()).c_str());
    pipe.stop();
    return 1;
  }
  r.startup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - launch).count();
  r.tags_up = tally.tags_seen();
  const double begin_unix = unix_now();
  const double begin_axis = sampler.now_s();
  tally.set_window(begin_unix, begin_unix + o.duration_s);
  std::fprintf(stderr, "bench_scale: %zu tags up after %.1f s; measuring %g s\n", r.tags_up, r.startup_s, o.duration_s);

  const auto window_end = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(o.duration_s));
  last_report = std::chrono::steady_clock::now();
  uwb::test::Process* killed = nullptr;  // the shard killed on purpose, until it is started again
  bool restarted = false;
  while (std::chrono::steady_clock::now() < window_end) {
    const auto left = window_end - std::chrono::steady_clock::now();
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(50ms, left));
    if (o.kill_shard >= 0) {
      auto& shard = pipe.localizers[static_cast<std::size_t>(o.kill_shard)];
      const double now = unix_now();
      if (killed == nullptr && !restarted && now - begin_unix >= o.kill_at_s) {
        tally.add_takeover_window(now, now + o.takeover_s);
        shard->signal(SIGKILL);
        shard->wait(5000ms);
        killed = shard.get();
        r.killed_at_s = now - begin_unix;
        std::fprintf(stderr, "bench_scale: shard %d killed (-9) at %.2f s\n", o.kill_shard, r.killed_at_s);
      } else if (killed != nullptr && now - begin_unix >= o.restart_at_s) {
        awaiting_return = true;
        shard = start_shard(o.kill_shard);
        killed = nullptr;
        restarted = true;
        r.restarted_at_s = now - begin_unix;
        std::fprintf(stderr, "bench_scale: shard %d started again at %.2f s\n", o.kill_shard, r.restarted_at_s);
      }
    }
    for (auto* p : pipe.all()) crashed = crashed || (p != killed && !p->running());
    if (std::chrono::steady_clock::now() - last_report > 30s) {
      last_report = std::chrono::steady_clock::now();
      const double elapsed = unix_now() - begin_unix;
      uint64_t in = 0;
      for (const auto& t : tally.per_tag()) in += t.in_window;
      std::fprintf(stderr, "bench_scale: %.0f s: %llu fixes in the window (%.4f of due so far)\n", elapsed,
                   static_cast<unsigned long long>(in), static_cast<double>(in) / (elapsed * layout.rate_hz * layout.tags));
    }
  }
  if (returned_at.load() > 0) r.returned_at_s = returned_at.load() - begin_unix;
  const double end_axis = sampler.now_s();
  std::this_thread::sleep_for(2s);  // fixes stamped in the window still in flight
  sampler.stop();
  r.load_average_end = load_average();
  pipe.stop();

  const auto per_tag = tally.per_tag();
  r.per_tag_due = static_cast<uint64_t>(std::llround(o.duration_s * layout.rate_hz));
  r.fixes_due = r.per_tag_due * static_cast<uint64_t>(layout.tags);
  r.per_tag_min = UINT64_MAX;
  for (const auto& t : per_tag) {
    r.fixes_delivered += t.in_window;
    r.fixes_missing_gaps += t.missing;
    r.fixes_missing_in_takeover += t.missing_in_takeover;
    r.fixes_repeated += t.repeated;
    r.fixes_repeated_in_takeover += t.repeated_in_takeover;
    r.per_tag_min = std::min(r.per_tag_min, t.in_window);
    if (t.in_window + 1 < r.per_tag_due) ++r.tags_short;
  }
  r.takeover_windows = tally.takeover_counts();
  r.delivered_ratio = static_cast<double>(r.fixes_delivered) / static_cast<double>(r.fixes_due);
  r.per_tag_min_ratio = static_cast<double>(r.per_tag_min) / static_cast<double>(r.per_tag_due);
  r.latency = tally.latency();
  const auto samples = sampler.samples();
  std::vector<std::string> names;
  for (std::size_t i = 0; i < watched.size(); ++i) {
    names.push_back(watched[i].name);
    r.processes.push_back(uwb::bench::summarize(watched[i].name, samples, i, begin_axis, end_axis));
  }
  // Each localizer's fixes: those of the tags its shard serves (when all shards stay up).
  for (std::size_t t = 0; o.kill_shard < 0 && t < per_tag.size(); ++t) {
    const int k = layout.shards == 1 ? 0 : uwb::dds::shard_of(dep.tag_ids[t], uwb::dds::all_shards(layout.shards));
    for (auto& p : r.processes)
      if (p.name == localizer_name(k, layout.shards)) p.fixes += per_tag[t].in_window;
  }

  if (!o.plot_dir.empty()) {
    fs::create_directories(o.plot_dir);
    const std::string csv = (fs::path(o.plot_dir) / (fs::path(o.plot_name).stem().string() + ".csv")).string();
    const std::string png = (fs::path(o.plot_dir) / o.plot_name).string();
    uwb::bench::write_series_csv(samples, names, begin_axis, end_axis, csv);
    const std::string script = UWB_SCALE_PLOT_SCRIPT;
    const std::string title = fmt::format("{} anchors, {} tags at {:g} Hz, {} bridges", layout.anchors, layout.tags,
                                          layout.rate_hz, r.bridges);
    const auto [rc, out] = uwb::test::run("/usr/bin/python3", {script, csv, png, title}, 120000ms);
    if (rc == 0) {
      r.plot_file = fs::proximate(fs::absolute(png), fs::absolute(o.link_base)).string();
    } else {
      std::fprintf(stderr, "bench_scale: no plot (%s exited %d): %s\n", script.c_str(), rc, out.c_str());
    }
    fs::remove(csv);
  }

  std::printf("bench_scale: %d anchors, %d tags at %g Hz for %g s through %d bridges (after %.1f s start-up)\n",
              r.anchors, r.tags, r.rate_hz, r.duration_s, r.bridges, r.startup_s);
  std::printf("fixes due %llu, delivered %llu, ratio %.4f (goal 1.0); per tag min %llu of %llu; gaps %llu\n",
              static_cast<unsigned long long>(r.fixes_due), static_cast<unsigned long long>(r.fixes_delivered),
              r.delivered_ratio, static_cast<unsigned long long>(r.per_tag_min),
              static_cast<unsigned long long>(r.per_tag_due), static_cast<unsigned long long>(r.fixes_missing_gaps));
  for (std::size_t i = 0; i < r.takeover_windows.size(); ++i)
    std::printf("takeover window %zu (%s): missing %llu, fixed twice %llu\n", i, i == 0 ? "kill" : "hand-back",
                static_cast<unsigned long long>(r.takeover_windows[i].first),
                static_cast<unsigned long long>(r.takeover_windows[i].second));
  std::printf("fixed twice: %llu; in the takeover windows: missing %llu, fixed twice %llu\n",
              static_cast<unsigned long long>(r.fixes_repeated), static_cast<unsigned long long>(r.fixes_missing_in_takeover),
              static_cast<unsigned long long>(r.fixes_repeated_in_takeover));
  std::printf("latency bridge read -> fix here: p50 %.2f ms, p99 %.2f ms, max %.1f ms\n", r.latency.p50_ms,
              r.latency.p99_ms, r.latency.max_ms);
  std::printf("%-26s %8s %10s %10s %10s %12s\n", "process", "CPU %", "RSS0 MiB", "RSS1 MiB", "max MiB", "MiB/min");
  for (const auto& p : r.processes)
    std::printf("%-26s %8.1f %10.1f %10.1f %10.1f %+12.3f\n", p.name.c_str(), p.cpu_percent, p.rss_start_mib,
                p.rss_end_mib, p.rss_max_mib, p.rss_slope_mib_per_min);
  if (crashed) std::printf("a process exited during the window (see above)\n");
  if (!o.json.empty()) uwb::bench::write_json(r, o.json);
  if (!o.markdown.empty()) uwb::bench::write_markdown(r, o.markdown);
  if (o.keep) {
    std::printf("logs kept: ");
    for (const auto& e : fs::directory_iterator(dir.path()))
      if (e.path().extension() == ".log") {
        const fs::path keep = fs::temp_directory_path() / ("bench_scale_" + e.path().filename().string());
        fs::copy_file(e.path(), keep, fs::copy_options::overwrite_existing);
        std::printf("%s ", keep.c_str());
      }
    std::printf("\n");
  }
  return crashed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli("Scale benchmark: anchors x tags at a rate through uwb_sim -> uwb_bridge -> uwb_localizer", "bench_scale");
  Options o;
  o.layout.domain_id = uwb::test::domain::kBenchScale;
  cli.add_option("--anchors", o.layout.anchors, "anchors (on a square grid, 10 m pitch)")->capture_default_str();
  cli.add_option("--tags", o.layout.tags, "PANS tag devices")->capture_default_str();
  cli.add_option("--rate-hz", o.layout.rate_hz, "update rate of every tag")->capture_default_str();
  cli.add_option("--duration-s", o.duration_s, "measurement window, from when every tag has a fix")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 86400.0));
  cli.add_option("--devices-per-bridge", o.devices_per_bridge, "tag devices per uwb_bridge process")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cli.add_option("--shards", o.layout.shards, "uwb_localizer processes sharing the tags (localizer.shards)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cli.add_option("--kill-shard", o.kill_shard, "kill -9 this shard during the window (-1: none)")
      ->capture_default_str()
      ->check(CLI::Range(-1, 63));
  cli.add_option("--kill-at-s", o.kill_at_s, "when, into the window")->capture_default_str();
  cli.add_option("--restart-at-s", o.restart_at_s, "when the killed shard starts again")->capture_default_str();
  cli.add_option("--takeover-s", o.takeover_s, "how long after a kill or restart fixes may be missing or twice")
      ->capture_default_str();
  cli.add_option("--devices-netns", o.devices_netns, "network namespace of uwb_sim and the bridges (ip netns exec)");
  cli.add_option("--shard-netns", o.shard_netns, "network namespace of each shard, in shard order")->delimiter(',');
  cli.add_option("--startup-timeout-s", o.startup_timeout_s, "how long every tag may take to deliver a fix")
      ->capture_default_str();
  cli.add_option("--domain", o.layout.domain_id, "DDS domain id")->capture_default_str()->check(CLI::Range(0, 232));
  cli.add_option("--seed", o.layout.seed, "tag placement and simulation seed")->capture_default_str();
  cli.add_option("--json", o.json, "write the results as JSON here");
  cli.add_option("--markdown", o.markdown, "write a markdown fragment (heading, command, tables, plot link) here");
  cli.add_option("--plot-dir", o.plot_dir, "where the RSS/CPU plot goes (empty: no plot)")->capture_default_str();
  cli.add_option("--plot-name", o.plot_name, "file name of the plot")->capture_default_str();
  cli.add_option("--link-base", o.link_base, "the markdown links the plot relative to this folder")->capture_default_str();
  cli.add_option("--write-deployment", o.deployment_copy, "also write the generated deployment file here");
  cli.add_option("--reader-depth", o.reader_depth, "history depth of the benchmark's /uwb/tags reader")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  cli.add_option("--qos-profiles", o.qos_profiles,
                 "Fast DDS XML profiles for the pipeline's processes (FASTRTPS_DEFAULT_PROFILES_FILE): a QoS variant")
      ->check(CLI::ExistingFile);
  cli.add_option("--log-level", o.log_level, "--log-level of the pipeline's processes")->capture_default_str();
  cli.add_flag("--keep-logs", o.keep, "copy the processes' logs to /tmp/bench_scale_*.log");
  CLI11_PARSE(cli, argc, argv);
  std::string command = "bench_scale";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  if (o.kill_shard >= o.layout.shards) {
    std::fprintf(stderr, "bench_scale: --kill-shard %d: there are %d shards\n", o.kill_shard, o.layout.shards);
    return 2;
  }
  if (o.kill_shard >= 0 && !(o.kill_at_s > 0 && o.restart_at_s > o.kill_at_s && o.restart_at_s < o.duration_s)) {
    std::fprintf(stderr, "bench_scale: expected 0 < --kill-at-s < --restart-at-s < --duration-s\n");
    return 2;
  }
  try {
    return run(o, command);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "bench_scale: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_scale: %s\n", e.what());
    return 1;
  }
}
