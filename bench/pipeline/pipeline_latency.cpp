// Pipeline latency: ranges written by this process -> the real uwb_localizer process -> TagFix
// received back here, over loopback DDS; beside it, in the same run, the raw Fast DDS latency of a
// sample of the same size through a plain echo process (bench_pipeline --echo). Both paths are
// two hops between processes; the raw one-way latency is half the echo round trip.
//
//   bench_pipeline [--samples 10000] [--rate 1000] [--domain 90] [--json FILE]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "process.hpp"
#include "uwb/app/cli.hpp"
#include "uwb/dds/convert.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/writer.hpp"

namespace {
namespace msg = uwb_msgs::msg;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const std::vector<Eigen::Vector3d> kAnchors = {{0, 0, 0.3}, {8, 0, 0.3}, {8, 6, 0.3}, {0, 6, 0.3}};

uwb::dds::ParticipantOptions participant(int domain, const char* name) {
  uwb::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = name;
  return o;
}

msg::RangeArray tag_update(uint16_t tag, uint32_t seq) {
  const Eigen::Vector3d truth(3.0, 2.5, 1.0);
  msg::RangeArray ra;
  ra.header(uwb::dds::make_header("bench"));
  ra.round(0);
  for (size_t i = 0; i < kAnchors.size(); ++i) {
    msg::Range r;
    r.stamp(ra.header().stamp());
    r.initiator(tag);
    r.responder(static_cast<uint16_t>(i + 1));
    r.kind(msg::Range_Constants::KIND_ANCHOR_TAG);
    r.distance(static_cast<float>((truth - kAnchors[i]).norm()));
    r.stddev(0.05f);
    r.samples(static_cast<uint16_t>(seq & 0xffff));
    ra.ranges().push_back(r);
  }
  return ra;
}

struct Stats {
  double p50, p99, max, mean;
  size_t n;
};

Stats stats_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  Stats s{};
  s.n = v.size();
  if (v.empty()) return s;
  auto q = [&](double p) { return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))]; };
  s.p50 = q(0.5);
  s.p99 = q(0.99);
  s.max = v.back();
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  return s;
}

int run_echo(int domain) {
  uwb::app::install_signal_handlers();
  uwb::dds::Participant p(participant(domain, "bench_echo"));
  uwb::dds::Writer<msg::RangeArrayPubSubType> pong(p, "/bench/pong", "ranges");
  uwb::dds::Reader<msg::RangeArrayPubSubType> ping(p, "/bench/ping", "ranges",
                                                   [&](const msg::RangeArray& r) { pong.publish(r); });
  while (uwb::app::sleep_unless_stopped(200ms)) {
  }
  return 0;
}

// Sends `samples` at `rate` Hz through `send`, collecting latencies (µs) that `rx` records by seq.
template <typename Send>
std::vector<double> measure(int samples, double rate, Send send, std::vector<Clock::time_point>& sent,
                            std::vector<Clock::time_point>& got, std::mutex& mu) {
  sent.assign(static_cast<size_t>(samples), Clock::time_point{});
  got.assign(static_cast<size_t>(samples), Clock::time_point{});
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
  auto next = Clock::now();
  for (int i = 0; i < samples; ++i) {
    std::this_thread::sleep_until(next);
    next += period;
    {
      std::lock_guard<std::mutex> l(mu);
      sent[static_cast<size_t>(i)] = Clock::now();
    }
    send(static_cast<uint32_t>(i));
  }
  std::this_thread::sleep_for(500ms);
  std::vector<double> lat;
  std::lock_guard<std::mutex> l(mu);
  for (int i = 0; i < samples; ++i)
    if (got[static_cast<size_t>(i)] != Clock::time_point{})
      lat.push_back(std::chrono::duration<double, std::micro>(got[static_cast<size_t>(i)] - sent[static_cast<size_t>(i)]).count());
  return lat;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli("Pipeline latency through uwb_localizer, beside raw Fast DDS latency", "bench_pipeline");
  int samples = 10000, domain = 90;
  double rate = 1000;
  bool echo = false;
  std::string json;
  cli.add_option("--samples", samples, "samples per path")->capture_default_str();
  cli.add_option("--rate", rate, "samples per second")->capture_default_str();
  cli.add_option("--domain", domain, "DDS domain id")->capture_default_str();
  cli.add_option("--json", json, "write the results as JSON here");
  cli.add_flag("--echo", echo, "run as the echo process of the raw measurement");
  CLI11_PARSE(cli, argc, argv);
  if (echo) return run_echo(domain);

  uwb::test::TempDir dir("bench_pipeline");
  const std::string cfg = dir.write(
      "d.yaml", "domain_id: " + std::to_string(domain) +
                    "\nnetwork: bench\nanchors:\n  - id: 1\n  - id: 2\n  - id: 3\n  - id: 4\nlocalizer:\n  dimensions: 2\n  tag_height: 1.0\n");
  const std::map<std::string, std::string> env{{"ROS_DOMAIN_ID", std::to_string(domain)}};
  uwb::test::Process localizer("uwb_localizer", {"--config", cfg, "--log-level", "warn"}, dir.file("loc.log"), env);
  uwb::test::Process echo_proc(argv[0], {"--echo", "--domain", std::to_string(domain)}, dir.file("echo.log"), env);

  uwb::dds::Participant p(participant(domain, "bench_pipeline"));
  std::mutex mu;
  std::vector<Clock::time_point> sent, got;
  auto record = [&](uint32_t seq) {
    std::lock_guard<std::mutex> l(mu);
    if (seq < got.size() && got[seq] == Clock::time_point{}) got[seq] = Clock::now();
  };
  uwb::dds::Writer<msg::AnchorMapPubSubType> maps(p, uwb::dds::kAnchors);
  uwb::dds::Writer<msg::RangeArrayPubSubType> ranges(p, uwb::dds::kRanges);
  // The localizer keeps the ranges' stamp in the fix; the bench finds the sequence number by stamp.
  std::map<std::pair<int32_t, uint32_t>, uint32_t> seq_of_stamp;
  uwb::dds::Reader<msg::TagFixPubSubType> fixes(p, uwb::dds::kTags, [&](const msg::TagFix& f) {
    uint32_t seq;
    {
      std::lock_guard<std::mutex> l(mu);
      auto it = seq_of_stamp.find({f.header().stamp().sec(), f.header().stamp().nanosec()});
      if (it == seq_of_stamp.end()) return;
      seq = it->second;
    }
    record(seq);
  });
  uwb::dds::Writer<msg::RangeArrayPubSubType> ping(p, "/bench/ping", "ranges");
  uwb::dds::Reader<msg::RangeArrayPubSubType> pong(p, "/bench/pong", "ranges",
                                                   [&](const msg::RangeArray& r) { record(r.round()); });

  msg::AnchorMap m;
  m.calibration_id(1);
  for (size_t i = 0; i < kAnchors.size(); ++i) {
    msg::Anchor a;
    a.id(static_cast<uint16_t>(i + 1));
    a.position(uwb::dds::to_point(kAnchors[i]));
    m.anchors().push_back(a);
  }
  maps.publish(m);
  const auto until = Clock::now() + 15s;
  while (Clock::now() < until && !(ranges.matched_readers() > 0 && fixes.matched_writers() > 0 &&
                                   ping.matched_readers() > 0 && pong.matched_writers() > 0))
    std::this_thread::sleep_for(20ms);
  if (ranges.matched_readers() == 0 || ping.matched_readers() == 0) {
    std::fprintf(stderr, "bench_pipeline: the localizer or echo process did not match\n%s\n%s\n",
                 localizer.output().c_str(), echo_proc.output().c_str());
    return 1;
  }
  std::this_thread::sleep_for(1s);  // the map reaches the localizer

  const auto raw_rtt = measure(
      samples, rate,
      [&](uint32_t seq) {
        msg::RangeArray r = tag_update(0x1A01, seq);
        r.round(seq);  // the echo keeps it
        ping.publish(r);
      },
      sent, got, mu);
  const auto pipeline = measure(
      samples, rate,
      [&](uint32_t seq) {
        msg::RangeArray r = tag_update(0x1A01, seq);
        {
          std::lock_guard<std::mutex> l(mu);
          seq_of_stamp[{r.header().stamp().sec(), r.header().stamp().nanosec()}] = seq;
        }
        ranges.publish(r);
      },
      sent, got, mu);
  localizer.stop();
  echo_proc.stop();

  std::vector<double> raw_one_way;
  for (double x : raw_rtt) raw_one_way.push_back(x / 2.0);
  const Stats r = stats_of(raw_one_way), rt = stats_of(raw_rtt), pl = stats_of(pipeline);
  std::printf("sample: RangeArray of 4 ranges, %d samples per path at %.0f Hz, loopback, same host\n", samples, rate);
  std::printf("%-36s %8s %8s %8s %8s %8s\n", "path", "n", "p50 us", "p99 us", "max us", "mean us");
  auto row = [](const char* name, const Stats& s) {
    std::printf("%-36s %8zu %8.1f %8.1f %8.1f %8.1f\n", name, s.n, s.p50, s.p99, s.max, s.mean);
  };
  row("raw Fast DDS one-way (RTT/2)", r);
  row("raw Fast DDS round trip (2 hops)", rt);
  row("ranges -> uwb_localizer -> TagFix", pl);
  std::printf("ratio pipeline p50 / raw one-way p50: %.2f (goal <= 2); pipeline p99 %.1f us (goal <= 1000)\n",
              pl.p50 / r.p50, pl.p99);
  if (!json.empty()) {
    std::ofstream f(json);
    auto obj = [](const Stats& s) {
      char b[200];
      std::snprintf(b, sizeof b, "{\"n\": %zu, \"p50_us\": %.2f, \"p99_us\": %.2f, \"max_us\": %.2f, \"mean_us\": %.2f}", s.n,
                    s.p50, s.p99, s.max, s.mean);
      return std::string(b);
    };
    f << "{\"samples\": " << samples << ", \"rate_hz\": " << rate << ", \"raw_one_way\": " << obj(r)
      << ", \"raw_round_trip\": " << obj(rt) << ", \"pipeline\": " << obj(pl) << "}\n";
  }
  return pl.n >= static_cast<size_t>(samples) * 99 / 100 ? 0 : 1;
}
