// Pipeline latency: ranges written by this process -> the real uwb_localizer process -> TagFix
// received back here, over loopback DDS. Beside it, in the same run and at the same rate, with a
// sample of the same size (a RangeArray of 4 tag ranges):
//  - the machine's floor: the same bytes through two pipes and a forked echo process;
//  - raw Fast DDS: a plain echo process whose DataReader listener writes each sample straight
//    back (bench_pipeline --echo raw), read here by a plain listener;
//  - the uwb::dds layer: the same echo through uwb::dds::Reader/Writer (--echo uwb), i.e. the
//    pipeline's two hops and hand-offs without the localizer's work.
// Every path is two hops between processes; one-way = round trip / 2. The raw, uwb::dds and
// pipeline paths take turns sample by sample (measure_interleaved); the floor runs first (it
// forks) and the pipeline with a plain listener last, each on its own.
//
//   bench_pipeline [--samples 10000] [--rate 1000] [--domain 91] [--json FILE]   (domain: tests/support/domains.hpp)
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "domains.hpp"
#include "latency_stats.hpp"
#include "pipe_floor.hpp"
#include "process.hpp"
#include "raw_dds.hpp"
#include "uwb/app/cli.hpp"
#include "uwb/dds/convert.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/writer.hpp"

namespace {
namespace msg = uwb_msgs::msg;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using uwb::bench::latency_json;
using uwb::bench::latency_stats;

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

size_t serialized_size(msg::RangeArray sample) {
  msg::RangeArrayPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  type.serialize(&sample, &payload);
  return payload.length;
}

int run_echo(int domain, const std::string& kind) {
  uwb::app::install_signal_handlers();
  uwb::dds::Participant p(participant(domain, "bench_echo"));
  if (kind == "raw") {
    uwb::bench::RawRangeWriter pong(p, "/bench/raw_pong");
    uwb::bench::RawReader<msg::RangeArrayPubSubType> ping(p, "/bench/raw_ping", "ranges",
                                                          [&](const msg::RangeArray& r) { pong.write(r); });
    while (uwb::app::sleep_unless_stopped(200ms)) {
    }
    return 0;
  }
  uwb::dds::Writer<msg::RangeArrayPubSubType> pong(p, "/bench/pong", "ranges");
  // As the nodes' non-blocking readers take their samples: in the listener (dds::Delivery).
  uwb::dds::Reader<msg::RangeArrayPubSubType> ping(p, "/bench/ping", "ranges",
                                                   [&](const msg::RangeArray& r) { pong.publish(r); },
                                                   uwb::dds::Delivery::InListener);
  while (uwb::app::sleep_unless_stopped(200ms)) {
  }
  return 0;
}

// Receive times by sequence number, written by the receiving threads.
class Arrivals {
 public:
  void reset(int samples) {
    std::lock_guard<std::mutex> l(mu_);
    got_.assign(static_cast<size_t>(samples), Clock::time_point{});
  }
  void record(uint32_t seq) {
    const auto now = Clock::now();
    std::lock_guard<std::mutex> l(mu_);
    if (seq < got_.size() && got_[seq] == Clock::time_point{}) got_[seq] = now;
  }
  std::vector<double> latencies_us(const std::vector<Clock::time_point>& sent) {
    std::lock_guard<std::mutex> l(mu_);
    std::vector<double> lat;
    for (size_t i = 0; i < sent.size() && i < got_.size(); ++i)
      if (got_[i] != Clock::time_point{}) lat.push_back(std::chrono::duration<double, std::micro>(got_[i] - sent[i]).count());
    return lat;
  }

 private:
  std::mutex mu_;
  std::vector<Clock::time_point> got_;
};

// Sends `samples` at `rate` Hz through `send(seq)`; latencies (µs) of those that came back.
template <typename Send>
std::vector<double> measure(int samples, double rate, Arrivals& arrivals, Send send) {
  arrivals.reset(samples);
  std::vector<Clock::time_point> sent(static_cast<size_t>(samples));
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
  auto next = Clock::now();
  for (int i = 0; i < samples; ++i) {
    std::this_thread::sleep_until(next);
    next += period;
    sent[static_cast<size_t>(i)] = Clock::now();
    send(static_cast<uint32_t>(i));
  }
  std::this_thread::sleep_for(500ms);
  return arrivals.latencies_us(sent);
}

// One path of an interleaved run: how to send its sample `seq`, where its answers are recorded.
struct Path {
  Arrivals* arrivals;
  std::function<void(uint32_t)> send;
};

// `samples` on each path, the paths taking turns tick by tick at `rate` Hz (path k at ticks k,
// k + n, k + 2n, ...): every path sees the machine as the others do, so the ratios between them do
// not depend on where the scheduler happened to put the processes while one path ran alone (a
// wake-up across processes costs several times more when it must wake another CPU than when both
// share one; docs/performance.md has the figures of a 2-vCPU guest). Latencies (µs) per path.
std::vector<std::vector<double>> measure_interleaved(int samples, double rate, const std::vector<Path>& paths) {
  std::vector<std::vector<Clock::time_point>> sent(paths.size(), std::vector<Clock::time_point>(static_cast<size_t>(samples)));
  for (const Path& path : paths) path.arrivals->reset(samples);
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
  auto next = Clock::now();
  for (int i = 0; i < samples; ++i)
    for (size_t k = 0; k < paths.size(); ++k) {
      std::this_thread::sleep_until(next);
      next += period;
      sent[k][static_cast<size_t>(i)] = Clock::now();
      paths[k].send(static_cast<uint32_t>(i));
    }
  std::this_thread::sleep_for(500ms);
  std::vector<std::vector<double>> out;
  for (size_t k = 0; k < paths.size(); ++k) out.push_back(paths[k].arrivals->latencies_us(sent[k]));
  return out;
}

std::vector<double> halved(std::vector<double> v) {
  for (double& x : v) x /= 2.0;
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli("Pipeline latency through uwb_localizer, beside the pipe floor and raw Fast DDS latency",
               "bench_pipeline");
  int samples = 10000, domain = uwb::test::domain::kBenchPipeline;
  double rate = 1000;
  std::string echo, json;
  cli.add_option("--samples", samples, "samples per path")->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_option("--rate", rate, "samples per second (the interleaved paths share it)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cli.add_option("--domain", domain, "DDS domain id")->capture_default_str();
  cli.add_option("--json", json, "write the results (with every sample) as JSON here");
  cli.add_option("--echo", echo, "run as an echo process: raw (plain Fast DDS listener) or uwb (uwb::dds)")
      ->check(CLI::IsMember({"raw", "uwb"}));
  CLI11_PARSE(cli, argc, argv);
  if (!echo.empty()) return run_echo(domain, echo);

  // The floor first: it forks, which must happen before any DDS thread exists.
  const size_t bytes = serialized_size(tag_update(0x1A01, 0));
  std::string why;
  const auto pipe_rtt = uwb::bench::pipe_round_trips(samples, rate, bytes, why);
  if (!pipe_rtt) {
    std::fprintf(stderr, "bench_pipeline: pipe floor: %s\n", why.c_str());
    return 1;
  }

  uwb::test::TempDir dir("bench_pipeline");
  const std::string cfg = dir.write(
      "d.yaml", "domain_id: " + std::to_string(domain) +
                    "\nnetwork: bench\nanchors:\n  - id: 1\n  - id: 2\n  - id: 3\n  - id: 4\nlocalizer:\n  dimensions: 2\n  tag_height: 1.0\n");
  const std::map<std::string, std::string> env{{"ROS_DOMAIN_ID", std::to_string(domain)}};
  uwb::test::Process localizer("uwb_localizer", {"--config", cfg, "--log-level", "warn"}, dir.file("loc.log"), env);
  uwb::test::Process raw_echo(argv[0], {"--echo", "raw", "--domain", std::to_string(domain)}, dir.file("raw.log"), env);
  uwb::test::Process uwb_echo(argv[0], {"--echo", "uwb", "--domain", std::to_string(domain)}, dir.file("uwb.log"), env);

  uwb::dds::Participant p(participant(domain, "bench_pipeline"));
  Arrivals raw_arrivals, uwb_arrivals, pipeline_arrivals;
  uwb::dds::Writer<msg::AnchorMapPubSubType> maps(p, uwb::dds::kAnchors);
  uwb::dds::Writer<msg::RangeArrayPubSubType> ranges(p, uwb::dds::kRanges);
  // The localizer keeps the ranges' stamp in the fix; the bench finds the sequence number by stamp.
  std::mutex stamp_mu;
  std::map<std::pair<int32_t, uint32_t>, uint32_t> seq_of_stamp;
  auto on_fix = [&](const msg::TagFix& f) {
    uint32_t seq;
    {
      std::lock_guard<std::mutex> l(stamp_mu);
      auto it = seq_of_stamp.find({f.header().stamp().sec(), f.header().stamp().nanosec()});
      if (it == seq_of_stamp.end()) return;
      seq = it->second;
    }
    pipeline_arrivals.record(seq);
  };
  // The application's side as the project's non-blocking readers read: uwb::dds::Reader in the
  // listener; later a plain Fast DDS listener instead (the same hop without our layer).
  auto fixes = std::make_unique<uwb::dds::Reader<msg::TagFixPubSubType>>(p, uwb::dds::kTags, on_fix,
                                                                        uwb::dds::Delivery::InListener);
  uwb::dds::Writer<msg::RangeArrayPubSubType> ping(p, "/bench/ping", "ranges");
  uwb::dds::Reader<msg::RangeArrayPubSubType> pong(p, "/bench/pong", "ranges",
                                                   [&](const msg::RangeArray& r) { uwb_arrivals.record(r.round()); },
                                                   uwb::dds::Delivery::InListener);
  uwb::bench::RawRangeWriter raw_ping(p, "/bench/raw_ping");
  uwb::bench::RawReader<msg::RangeArrayPubSubType> raw_pong(p, "/bench/raw_pong", "ranges",
                                                            [&](const msg::RangeArray& r) { raw_arrivals.record(r.round()); });

  msg::AnchorMap m;
  m.calibration_id(1);
  for (size_t i = 0; i < kAnchors.size(); ++i) {
    msg::Anchor a;
    a.id(static_cast<uint16_t>(i + 1));
    a.position(uwb::dds::to_point(kAnchors[i]));
    m.anchors().push_back(a);
  }
  maps.publish(m);
  auto matched = [&] {
    return ranges.matched_readers() > 0 && fixes->matched_writers() > 0 && ping.matched_readers() > 0 &&
           pong.matched_writers() > 0 && raw_ping.matched_readers() > 0 && raw_pong.matched_writers() > 0;
  };
  const auto until = Clock::now() + 15s;
  while (Clock::now() < until && !matched()) std::this_thread::sleep_for(20ms);
  if (!matched()) {
    std::fprintf(stderr, "bench_pipeline: the localizer or an echo process did not match\n%s\n%s\n%s\n",
                 localizer.output().c_str(), raw_echo.output().c_str(), uwb_echo.output().c_str());
    return 1;
  }
  std::this_thread::sleep_for(1s);  // the map reaches the localizer

  auto echo_sample = [](uint32_t seq) {
    msg::RangeArray r = tag_update(0x1A01, seq);
    r.round(seq);  // the echo keeps it
    return r;
  };
  auto send_ranges = [&](uint32_t seq) {
    msg::RangeArray r = tag_update(0x1A01, seq);
    {
      std::lock_guard<std::mutex> l(stamp_mu);
      seq_of_stamp[{r.header().stamp().sec(), r.header().stamp().nanosec()}] = seq;
    }
    ranges.publish(r);
  };
  const auto interleaved = measure_interleaved(
      samples, rate,
      {Path{&raw_arrivals, [&](uint32_t seq) { raw_ping.write(echo_sample(seq)); }},
       Path{&uwb_arrivals, [&](uint32_t seq) { ping.publish(echo_sample(seq)); }},
       Path{&pipeline_arrivals, send_ranges}});
  const std::vector<double>&raw_rtt = interleaved[0], &uwb_rtt = interleaved[1], &pipeline = interleaved[2];
  // The pipeline once more with a plain Fast DDS listener reading the fixes (on its own: the
  // localizer's TagFix writer has one reader at a time).
  fixes.reset();
  uwb::bench::RawReader<msg::TagFixPubSubType> plain_fixes(p, uwb::dds::kTags.ros_name, uwb::dds::kTags.profile, on_fix);
  const auto match_until = Clock::now() + 10s;
  while (Clock::now() < match_until && plain_fixes.matched_writers() == 0) std::this_thread::sleep_for(20ms);
  {
    std::lock_guard<std::mutex> l(stamp_mu);
    seq_of_stamp.clear();
  }
  const auto pipeline_plain = measure(samples, rate, pipeline_arrivals, send_ranges);
  localizer.stop();
  raw_echo.stop();
  uwb_echo.stop();

  const auto pipe_one_way = halved(*pipe_rtt), raw_one_way = halved(raw_rtt);
  const auto fl = latency_stats(pipe_one_way), r = latency_stats(raw_one_way), rt = latency_stats(raw_rtt),
             ut = latency_stats(uwb_rtt), pl = latency_stats(pipeline), pp = latency_stats(pipeline_plain);
  std::printf("sample: RangeArray of 4 ranges (%zu bytes serialized), %d samples per path at %.0f Hz, loopback, same host\n",
              bytes, samples, rate);
  std::printf("%-44s %7s %8s %8s %8s %8s %8s\n", "path", "n", "p50 us", "p90 us", "p99 us", "max us", "mean us");
  auto row = [](const char* name, const uwb::bench::LatencyStats& s) {
    std::printf("%-44s %7zu %8.1f %8.1f %8.1f %8.1f %8.1f\n", name, s.n, s.p50, s.p90, s.p99, s.max, s.mean);
  };
  row("floor: pipe one-way (RTT/2, forked echo)", fl);
  row("raw Fast DDS one-way (RTT/2, listener echo)", r);
  row("raw Fast DDS round trip (2 hops)", rt);
  row("uwb::dds echo round trip (2 hops)", ut);
  row("ranges -> uwb_localizer -> TagFix (2 hops)", pl);
  row("  the same, TagFix read by a plain listener", pp);
  std::printf("pipeline p50 / raw one-way p50: %.2f (goal <= 2); / raw round trip p50: %.2f; pipeline p99 %.1f us "
              "(goal <= 1000)\n",
              pl.p50 / r.p50, pl.p50 / rt.p50, pl.p99);
  if (!json.empty()) {
    std::ofstream f(json);
    f << "{\"samples\": " << samples << ", \"rate_hz\": " << rate << ", \"bytes\": " << bytes
      << ",\n \"pipe_one_way\": " << latency_json(pipe_one_way, true)
      << ",\n \"raw_one_way\": " << latency_json(raw_one_way, false)
      << ",\n \"raw_round_trip\": " << latency_json(raw_rtt, true)
      << ",\n \"uwb_round_trip\": " << latency_json(uwb_rtt, true)
      << ",\n \"pipeline\": " << latency_json(pipeline, true)
      << ",\n \"pipeline_plain_subscriber\": " << latency_json(pipeline_plain, true) << "}\n";
    if (!f) {
      std::fprintf(stderr, "bench_pipeline: cannot write %s\n", json.c_str());
      return 1;
    }
  }
  const size_t enough = static_cast<size_t>(samples) * 99 / 100;
  return pl.n >= enough && pp.n >= enough && rt.n >= enough && ut.n >= enough ? 0 : 1;
}
