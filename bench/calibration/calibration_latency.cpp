// Calibration latency: START published -> AnchorMap received, through the real uwb_calibrator
// process on loopback, for N anchors on a square / grid (period_s 0: calibrating only on command).
//  - software part: the bench answers the request's MEASURING status at once with the round
//    (every ordered pair, truth + N(0, 5 cm)), so only DDS hops and the solve are timed;
//  - included: uwb_sim emulates the TIERS firmware (the round takes N(N-1) x (pair_timeout_s +
//    M x measurement_interval_s), the limit printed beside it) and uwb_bridge delivers the round.
//
//   bench_calibration [--anchors 4,16,64] [--repetitions 100] [--tiers-anchors 4]
//                     [--tiers-repetitions 3] [--domain 92] [--json FILE]   (domains: tests/support/domains.hpp)
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "bench_deployment.hpp"
#include "calibration_probe.hpp"
#include "domains.hpp"
#include "latency_stats.hpp"
#include "process.hpp"
#include "round_messages.hpp"

namespace {
using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;
using uwb::bench::latency_json;
using uwb::bench::latency_stats;

constexpr double kSideM = 20.0;

uwb::dds::ParticipantOptions participant(int domain) {
  uwb::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "bench_calibration";
  return o;
}

struct SoftwareRun {
  int anchors = 0;
  int failures = 0;
  std::vector<double> total, measuring, round_to_map;  // µs
};

struct TiersRun {
  int anchors = 0;
  int failures = 0;
  double model_s = 0;
  std::vector<double> total, round, round_to_map;  // µs
};

std::string logs(const std::vector<const uwb::test::Process*>& processes) {
  std::string s;
  for (const auto* p : processes) s += "--- " + p->log_file() + "\n" + p->output();
  return s;
}

std::optional<SoftwareRun> software_part(int anchors, int repetitions, int warmup, int domain) {
  uwb::test::TempDir dir("bench_calibration");
  uwb::bench::BenchDeployment d;
  d.domain_id = domain;
  d.truth = uwb::bench::bench_layout(anchors, kSideM);
  const std::string cfg = dir.write("deploy.yaml", uwb::bench::deployment_yaml(d));
  const std::map<std::string, std::string> env{{"ROS_DOMAIN_ID", std::to_string(domain)}};
  uwb::test::Process calibrator("uwb_calibrator", {"--config", cfg, "--log-level", "warn"}, dir.file("cal.log"), env);

  uwb::dds::Participant p(participant(domain));
  uwb::bench::CalibrationProbe probe(p, false);
  if (!probe.wait_matched(1, 15s)) {
    std::fprintf(stderr, "bench_calibration: uwb_calibrator did not match\n%s", logs({&calibrator}).c_str());
    return std::nullopt;
  }
  std::mt19937_64 rng(500 + static_cast<unsigned>(anchors));
  std::vector<msg::RangeArray> rounds;
  // 5 measurements of sigma 5 cm a pair: the mean is off by N(0, 5 cm / sqrt(5)).
  for (int k = 0; k < 8; ++k)
    rounds.push_back(uwb::test::inter_anchor_round(d.truth, 1, "bench", 0.05 / std::sqrt(5.0), 0.05, 5, rng));

  SoftwareRun run;
  run.anchors = anchors;
  for (int k = 0; k < warmup + repetitions; ++k) {
    std::string why;
    const auto t = probe.request(static_cast<uint32_t>(k + 1), &rounds[static_cast<size_t>(k) % rounds.size()], 10s, why);
    if (!t) {
      ++run.failures;
      std::fprintf(stderr, "bench_calibration: %d anchors, request %d: %s\n", anchors, k + 1, why.c_str());
      continue;
    }
    if (k < warmup) continue;
    run.total.push_back(t->map_us);
    run.measuring.push_back(t->measuring_us);
    run.round_to_map.push_back(t->map_us - t->round_us);
  }
  calibrator.stop();
  return run;
}

std::optional<TiersRun> tiers_included(int anchors, int repetitions, int domain) {
  uwb::test::TempDir dir("bench_calibration_tiers");
  uwb::bench::BenchDeployment d;
  d.domain_id = domain;
  d.truth = uwb::bench::bench_layout(anchors, kSideM);
  d.tiers_port = dir.file("anchor1");
  const double model_s = uwb::bench::tiers_round_model_s(anchors, d.measurements_per_pair);
  d.round_timeout_s = 2.0 * model_s + 10.0;
  const std::string cfg = dir.write("deploy.yaml", uwb::bench::deployment_yaml(d));
  const std::map<std::string, std::string> env{{"ROS_DOMAIN_ID", std::to_string(domain)}};
  uwb::test::Process sim("uwb_sim", {"--config", cfg, "--log-level", "warn"}, dir.file("sim.log"), env);
  uwb::test::Process bridge("uwb_bridge", {"--config", cfg, "--log-level", "warn"}, dir.file("bridge.log"), env);
  uwb::test::Process calibrator("uwb_calibrator", {"--config", cfg, "--log-level", "warn"}, dir.file("cal.log"), env);

  uwb::dds::Participant p(participant(domain));
  uwb::bench::CalibrationProbe probe(p, true);
  if (!probe.wait_matched(2, 20s)) {
    std::fprintf(stderr, "bench_calibration: the bridge or calibrator did not match\n%s",
                 logs({&sim, &bridge, &calibrator}).c_str());
    return std::nullopt;
  }
  std::this_thread::sleep_for(1s);  // the bridge opens the emulated device

  TiersRun run;
  run.anchors = anchors;
  run.model_s = model_s;
  const auto timeout = std::chrono::milliseconds(static_cast<long>(1000 * (2.0 * model_s + 10.0)));
  for (int k = 0; static_cast<int>(run.total.size()) < repetitions && run.failures <= 2; ++k) {
    std::string why;
    const auto t = probe.request(static_cast<uint32_t>(k + 1), nullptr, timeout, why);
    if (!t || t->round_us <= 0) {
      ++run.failures;
      std::fprintf(stderr, "bench_calibration: tiers, %d anchors, request %d: %s\n", anchors, k + 1,
                   t ? "the round was not seen on /uwb/ranges" : why.c_str());
      continue;
    }
    run.total.push_back(t->map_us);
    run.round.push_back(t->round_us);
    run.round_to_map.push_back(t->map_us - t->round_us);
  }
  calibrator.stop();
  bridge.stop();
  sim.stop();
  if (run.total.empty()) {
    std::fprintf(stderr, "bench_calibration: no tiers round at %d anchors\n%s", anchors,
                 logs({&sim, &bridge, &calibrator}).c_str());
    return std::nullopt;
  }
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli("START -> AnchorMap latency through the real uwb_calibrator, without and with the emulated "
               "TIERS round time",
               "bench_calibration");
  std::vector<int> anchors{4, 16, 64}, tiers_anchors{4};
  int repetitions = 100, warmup = 5, tiers_repetitions = 3, domain = uwb::test::domain::kBenchCalibration;
  std::string json;
  cli.add_option("--anchors", anchors, "anchor counts of the software part")->delimiter(',')->capture_default_str();
  cli.add_option("--repetitions", repetitions, "requests per anchor count (software part)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--warmup", warmup, "requests not timed first")->check(CLI::NonNegativeNumber)->capture_default_str();
  cli.add_option("--tiers-anchors", tiers_anchors,
                 "anchor counts run through uwb_sim + uwb_bridge (a round takes ~1 s at 4, ~20 s at 16)")
      ->delimiter(',')->capture_default_str();
  cli.add_option("--tiers-repetitions", tiers_repetitions, "rounds per anchor count through the emulator")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--domain", domain, "DDS domain id (the emulated runs use the next one)")->capture_default_str();
  cli.add_option("--json", json, "write the results as JSON here");
  CLI11_PARSE(cli, argc, argv);
  for (int n : anchors)
    if (n < 3) {
      std::fprintf(stderr, "bench_calibration: --anchors %d: a calibration needs at least 3 anchors\n", n);
      return 2;
    }
  for (int n : tiers_anchors)
    if (n < 3) {
      std::fprintf(stderr, "bench_calibration: --tiers-anchors %d: a calibration needs at least 3 anchors\n", n);
      return 2;
    }

  std::vector<SoftwareRun> software;
  for (int n : anchors) {
    auto r = software_part(n, repetitions, warmup, domain);
    if (!r) return 1;
    software.push_back(std::move(*r));
  }
  std::vector<TiersRun> tiers;
  for (int n : tiers_anchors) {
    auto r = tiers_included(n, tiers_repetitions, domain + 1);  // kBenchCalibrationEmulated by default
    if (!r) return 1;
    tiers.push_back(std::move(*r));
  }

  std::printf("calibration latency: START published -> AnchorMap received, real uwb_calibrator process, loopback\n");
  std::printf("software part (the round answered at once on MEASURING), ms:\n");
  std::printf("%8s %6s %9s %9s %9s %9s | %16s %16s\n", "anchors", "n", "p50", "p90", "p99", "max", "START->MEASURING",
              "round->map p50");
  for (const auto& r : software) {
    const auto s = latency_stats(r.total);
    std::printf("%8d %6zu %9.3f %9.3f %9.3f %9.3f | %16.3f %16.3f%s\n", r.anchors, s.n, s.p50 / 1e3, s.p90 / 1e3,
                s.p99 / 1e3, s.max / 1e3, latency_stats(r.measuring).p50 / 1e3, latency_stats(r.round_to_map).p50 / 1e3,
                r.failures ? fmt::format("  ({} failed)", r.failures).c_str() : "");
  }
  std::printf("included (uwb_sim's emulated TIERS round through uwb_bridge), s; limit = the emulated round itself:\n");
  std::printf("%8s %6s %12s %14s %14s %14s %16s\n", "anchors", "n", "limit (model)", "START->round p50", "START->map p50",
              "START->map max", "over limit p50 ms");
  for (const auto& r : tiers) {
    const auto s = latency_stats(r.total);
    std::printf("%8d %6zu %12.3f %14.3f %14.3f %14.3f %16.1f\n", r.anchors, s.n, r.model_s,
                latency_stats(r.round).p50 / 1e6, s.p50 / 1e6, s.max / 1e6, (s.p50 / 1e3) - 1e3 * r.model_s);
  }
  std::printf("model for every anchor count: START->map = round time N(N-1)(0.065 s + 5 x 0.0035 s) + software part:\n");
  for (const auto& r : software)
    std::printf("%8d anchors: %9.3f s + %7.3f ms\n", r.anchors, uwb::bench::tiers_round_model_s(r.anchors, 5),
                latency_stats(r.total).p50 / 1e3);

  if (!json.empty()) {
    std::ofstream f(json);
    f << "{\"side_m\": " << kSideM << ", \"software\": [";
    for (size_t i = 0; i < software.size(); ++i) {
      const auto& r = software[i];
      f << (i ? ", " : "") << "{\"anchors\": " << r.anchors << ", \"failures\": " << r.failures
        << ", \"model_round_s\": " << uwb::bench::tiers_round_model_s(r.anchors, 5)
        << ", \"total\": " << latency_json(r.total, true) << ", \"measuring\": " << latency_json(r.measuring, false)
        << ", \"round_to_map\": " << latency_json(r.round_to_map, false) << "}";
    }
    f << "], \"tiers\": [";
    for (size_t i = 0; i < tiers.size(); ++i) {
      const auto& r = tiers[i];
      f << (i ? ", " : "") << "{\"anchors\": " << r.anchors << ", \"failures\": " << r.failures
        << ", \"model_round_s\": " << r.model_s << ", \"total\": " << latency_json(r.total, true)
        << ", \"round\": " << latency_json(r.round, false) << ", \"round_to_map\": " << latency_json(r.round_to_map, false)
        << "}";
    }
    f << "]}\n";
    if (!f) {
      std::fprintf(stderr, "bench_calibration: cannot write %s\n", json.c_str());
      return 1;
    }
  }
  for (const auto& r : software)
    if (r.total.size() < static_cast<size_t>(repetitions) * 9 / 10) return 1;
  return 0;
}
