// kill -9 of every participant under the supervisor, 10 times each, during a demo-sized run:
// uwb_launch runs uwb_sim (4 TIERS anchors on drifting robots, 3 PANS tags: 2 shell, 1 TLV), one
// uwb_bridge per anchor, one for the tags, uwb_calibrator (period 3 s, a state file in a temp
// folder) and uwb_localizer. A test participant records every TagFix and AnchorMap. Each cycle:
//   1. kill -9 the calibrator and the four anchor bridges: the localizer must keep publishing
//      fixes with the last map while they are down; the restarted calibrator republishes the map
//      of its state file (calibration_id not reset), the restarted bridges reopen their devices,
//      and a newer round through them gives a newer map;
//   2. kill -9 the localizer: fixes stop until it is back;
//   3. kill -9 the tag bridge: fixes stop until it has reopened the three tag devices.
// Fixes lost per kill are counted from the gaps in each tag's fix stamps (10 Hz streams) and held
// against a bound derived from the restart time; the numbers are printed.
// This test is why our default participant profile has no shared memory: with Fast DDS 2.9's, a
// participant restarted after kill -9 often never heard from its peers again (qos/uwb_profiles.xml).
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "domains.hpp"
#include "process.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"

namespace {
using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;
using uwb::test::eventually;
using Wall = std::chrono::system_clock;

constexpr int kCycles = 10;
constexpr double kStreamPeriodS = 0.1;  // PANS 10 Hz
constexpr double kBackoffS = 0.5;       // max_backoff_s below: every restart after 0.5 s
constexpr double kBaselineS = 5.0;      // fixes per second per tag: counted over this before the first kill
const std::vector<uint16_t> kTags = {0x1A01, 0x1A02, 0x1A03};

double now_s() { return std::chrono::duration<double>(Wall::now().time_since_epoch()).count(); }

std::string deployment(int domain, const std::string& dir) {
  std::ostringstream y;
  y << "domain_id: " << domain << "\nnetwork: demo\n"
    << "anchors:\n  - {id: 1, height: 0.3}\n  - {id: 2, height: 0.3}\n  - {id: 3, height: 0.3}\n  - {id: 4, height: 0.3}\n"
    << "calibrator: {dimensions: 2, measurements_per_pair: 5, period_s: 3, round_timeout_s: 4, state_file: " << dir
    << "/state/anchors.yaml}\n"
    << "localizer: {dimensions: 2, tag_height: 1.0}\n"
    << "devices:\n";
  for (int i = 1; i <= 4; ++i)
    y << "  - {port: " << dir << "/anchor" << i << ", protocol: tiers-autocal, role: anchor, id: " << i
      << ", range_offset: -0.3574}\n";
  y << "  - {port: " << dir << "/tag1, protocol: pans-shell, role: tag, id: 0x1A01}\n"
    << "  - {port: " << dir << "/tag2, protocol: pans-shell, role: tag, id: 0x1A02}\n"
    << "  - {port: " << dir << "/tag3, protocol: pans-tlv, role: tag, id: 0x1A03}\n"
    << "sim:\n  seed: 7\n  step_s: 0.5\n  steps: 0\n  area: {min: [-5.0, -5.0, 0.0], max: [20.0, 12.0, 2.0]}\n"
    << "  anchors:\n"
    << "    - {id: 1, position: [0.0, 0.0, 0.3], motion: {model: paper, velocity: [0.08, 0.02, 0.0], noise: 0.03, max_step: 0.1}}\n"
    << "    - {id: 2, position: [8.0, 0.0, 0.3], motion: {model: paper, velocity: [0.10, -0.02, 0.0], noise: 0.03, max_step: 0.1}}\n"
    << "    - {id: 3, position: [8.0, 6.0, 0.3], motion: {model: paper, velocity: [0.06, 0.04, 0.0], noise: 0.03, max_step: 0.1}}\n"
    << "    - {id: 4, position: [0.0, 6.0, 0.3], motion: {model: paper, velocity: [0.08, 0.00, 0.0], noise: 0.03, max_step: 0.1}}\n"
    << "  tags:\n"
    << "    - {id: 0x1A01, position: [2.5, 2.0, 1.0], motion: {model: in_hull, noise: 0.01}}\n"
    << "    - {id: 0x1A02, position: [5.5, 4.0, 1.0], motion: {model: in_hull, noise: 0.01}}\n"
    << "    - {id: 0x1A03, position: [4.0, 3.0, 1.0], motion: {model: in_hull, noise: 0.01}}\n"
    << "  ranging:\n"
    << "    anchors: {sigma: 0.035, sigma_per_m: 0.001, offset: 0.3574, quantum: 0.01}\n"
    << "    tags: {sigma: 0.04, sigma_per_m: 0.001, quantum: 0.001}\n"
    << "  pans: {max_anchors: 4, anchor_positions: initial}\n";
  // Every participant restarted after 0.5 s however often it is killed (the default backoff
  // doubles up to 8 s for a crash loop), and not given up before the 10 kills.
  const std::string restart = ", wait_for_ports: true, max_restarts: 50, max_backoff_s: " + std::to_string(kBackoffS);
  y << "launch:\n  grace_s: 3\n  processes:\n"
    << "    - {name: sim, executable: uwb_sim, restart: never, ends_launch: true}\n";
  for (int i = 1; i <= 4; ++i)
    y << "    - {name: bridge_anchor" << i << ", executable: uwb_bridge, args: [--device, " << dir << "/anchor" << i
      << "]" << restart << "}\n";
  y << "    - {name: bridge_tags, executable: uwb_bridge, args: [--device, " << dir << "/tag1, --device, " << dir
    << "/tag2, --device, " << dir << "/tag3]" << restart << "}\n"
    << "    - {name: calibrator, executable: uwb_calibrator" << restart << "}\n"
    << "    - {name: localizer, executable: uwb_localizer" << restart << "}\n";
  return y.str();
}

struct Recorder {
  std::mutex mutex;
  std::map<uint16_t, std::vector<double>> fix_stamps;  // per tag, header stamps (time of the ranges)
  std::map<uint16_t, std::vector<double>> fix_rx;      // per tag, when received
  std::vector<std::pair<double, uint32_t>> maps;       // (received, calibration_id)

  size_t fixes_since(uint16_t tag, double t) {
    std::lock_guard<std::mutex> l(mutex);
    const auto& v = fix_rx[tag];
    return static_cast<size_t>(v.end() - std::lower_bound(v.begin(), v.end(), t));
  }
  size_t maps_since(double t) {
    std::lock_guard<std::mutex> l(mutex);
    size_t n = 0;
    for (const auto& m : maps) n += m.first >= t;
    return n;
  }
};

// Is `pid` the process of ours: running with our deployment file on its command line?
bool runs_config(pid_t pid, const std::string& cfg) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/cmdline");
  std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return cmdline.find(cfg) != std::string::npos;
}

size_t count_of(const std::string& file, const std::string& what) {
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Does `what` appear in `file` after its first `offset` bytes?
bool appears_after(const std::string& file, size_t offset, const std::string& what) {
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.size() > offset && text.find(what, offset) != std::string::npos;
}

size_t file_size(const std::string& file) {
  std::error_code ec;
  const auto n = std::filesystem::file_size(file, ec);
  return ec ? 0 : static_cast<size_t>(n);
}

struct Kill {
  std::string kind;
  double at = 0;           // wall time of the kill
  double restart_s = 0;    // until uwb_launch reported the new pid
  double recovered_s = 0;  // until the kind's own criterion held
};

TEST(FaultsKill, EveryParticipantTenTimes) {
  const int domain = uwb::test::domain::kFaultsKill;
  uwb::test::TempDir dir("faults_kill");
  const std::string cfg = dir.write("deploy.yaml", deployment(domain, dir.path()));
  Recorder rec;
  uwb::dds::ParticipantOptions po;
  po.domain_id = domain;
  po.name = "faults_kill_test";
  uwb::dds::Participant participant(po);
  uwb::dds::Reader<msg::TagFixPubSubType> fixes(participant, uwb::dds::kTags, [&](const msg::TagFix& f) {
    std::lock_guard<std::mutex> l(rec.mutex);
    rec.fix_stamps[f.tag()].push_back(uwb::dds::to_seconds(f.header().stamp()));
    rec.fix_rx[f.tag()].push_back(now_s());
  });
  uwb::dds::Reader<msg::AnchorMapPubSubType> maps(participant, uwb::dds::kAnchors, [&](const msg::AnchorMap& m) {
    std::lock_guard<std::mutex> l(rec.mutex);
    rec.maps.emplace_back(now_s(), m.calibration_id());
  });

  uwb::test::Process launch("uwb_launch", {cfg, "--quiet"}, dir.file("launch.log"),
                            {{"ROS_DOMAIN_ID", std::to_string(domain)}});
  const std::string logs = "/tmp/uwb_launch_" + std::to_string(launch.pid()) + "/logs/";
  struct CleanLogs {
    std::string path;
    ~CleanLogs() {
      if (::testing::Test::HasFailure()) {
        std::printf("children's logs kept in %s\n", path.c_str());
        return;
      }
      std::error_code ec;
      std::filesystem::remove_all(std::filesystem::path(path).parent_path().parent_path(), ec);
    }
  } clean{logs};
  auto all_fixing = [&](double since) {
    for (uint16_t t : kTags)
      if (rec.fixes_since(t, since) < 3) return false;
    return true;
  };
  // Up: fixes from every tag with a map, and a first map.
  ASSERT_TRUE(eventually([&] { return all_fixing(now_s() - 1.0) && rec.maps_since(0) > 0; }, 60s))
      << launch.output();
  // The baseline rate is counted over the 5 s before the first kill: all of them steady streaming.
  std::this_thread::sleep_for(std::chrono::duration<double>(kBaselineS + 1.0));

  std::vector<Kill> kills;
  // kill -9 the named children; waits for uwb_launch to report new pids, then for `recovered`.
  auto kill_and_wait = [&](const std::string& kind, const std::vector<std::string>& names, auto after_kill,
                           auto recovered) {
    std::vector<pid_t> old;
    for (const auto& n : names) {
      const pid_t pid = uwb::test::last_started_pid(launch.output(), n);
      ASSERT_GT(pid, 0) << n << "\n" << launch.output();
      ASSERT_TRUE(runs_config(pid, cfg)) << n << " (pid " << pid << ") is not ours";
      old.push_back(pid);
    }
    Kill k;
    k.kind = kind;
    k.at = now_s();
    for (pid_t pid : old) ASSERT_EQ(::kill(pid, SIGKILL), 0);
    after_kill();
    ASSERT_TRUE(eventually(
        [&] {
          for (size_t i = 0; i < names.size(); ++i) {
            const pid_t now = uwb::test::last_started_pid(launch.output(), names[i]);
            if (now == old[i] || now <= 0) return false;
          }
          return true;
        },
        20s))
        << kind << ": not restarted\n" << launch.output();
    k.restart_s = now_s() - k.at;
    ASSERT_TRUE(eventually([&] { return recovered(k.at); }, 30s)) << kind << ": not recovered\n" << launch.output();
    k.recovered_s = now_s() - k.at;
    kills.push_back(k);
  };

  std::vector<uint32_t> id_before_kill, id_after_restart;
  for (int cycle = 0; cycle < kCycles; ++cycle) {
    // 1. The calibrator and the anchor bridges. Recovered: the restarted calibrator's map (from
    //    its state file) arrived, and every anchor bridge reopened its device again.
    // The anchor bridges' logs so far (the killed processes write no more): the restarted ones
    // must report their device open ("anchorN: idle") after that.
    std::vector<size_t> log_end;
    kill_and_wait("calibrator+anchor bridges",
                  {"calibrator", "bridge_anchor1", "bridge_anchor2", "bridge_anchor3", "bridge_anchor4"},
                  [&] {
                    for (int i = 1; i <= 4; ++i)
                      log_end.push_back(file_size(logs + "bridge_anchor" + std::to_string(i) + ".log"));
                  },
                  [&](double since) {
                    // After the 0.5 s backoff: a map of the new process, not one in flight from the old.
                    if (rec.maps_since(since + kBackoffS) == 0) return false;
                    for (int i = 1; i <= 4; ++i)
                      if (!appears_after(logs + "bridge_anchor" + std::to_string(i) + ".log",
                                         log_end[static_cast<size_t>(i - 1)], "anchor" + std::to_string(i) + ": idle"))
                        return false;
                    return true;
                  });
    if (HasFatalFailure()) return;
    // The first map of the new process (received after uwb_launch reported it) against the last
    // one received before. (The map that ended the wait above may be one of the old process's
    // handed to our reader late, on a loaded machine: wait for one after the restart.)
    const double restarted = kills.back().at + kills.back().restart_s;
    ASSERT_TRUE(eventually([&] { return rec.maps_since(restarted) > 0; }, 20s))
        << "cycle " << cycle << ": no map from the restarted calibrator\n" << launch.output();
    {
      std::lock_guard<std::mutex> l(rec.mutex);
      uint32_t before = 0;
      for (const auto& m : rec.maps) {
        if (m.first < restarted) {
          before = m.second;
          continue;
        }
        id_before_kill.push_back(before);
        id_after_restart.push_back(m.second);
        break;
      }
    }
    // ... and it calibrates again: a map of a newer round through the restarted anchor bridges.
    ASSERT_EQ(id_after_restart.size(), static_cast<size_t>(cycle + 1));
    ASSERT_TRUE(eventually(
        [&] {
          std::lock_guard<std::mutex> l(rec.mutex);
          return rec.maps.back().second > id_after_restart.back();
        },
        20s))
        << "cycle " << cycle << ": no calibration after the restart\n" << launch.output();
    // 2. The localizer. Recovered: fixes of every tag again.
    kill_and_wait("localizer", {"localizer"}, [] {}, [&](double since) { return all_fixing(since); });
    if (HasFatalFailure()) return;
    // 3. The tag bridge. Recovered: fixes of every tag again (its three devices reopened).
    kill_and_wait("tag bridge", {"bridge_tags"}, [] {}, [&](double since) { return all_fixing(since); });
    if (HasFatalFailure()) return;
  }
  launch.signal(SIGTERM);
  const auto status = launch.wait(15s);
  ASSERT_TRUE(status.has_value()) << launch.output();
  EXPECT_EQ(*status, 0) << launch.output();

  std::lock_guard<std::mutex> l(rec.mutex);
  // calibration_id never goes back, over 10 calibrator restarts; each restart republishes the map
  // of the state file: the id of the last map before the kill.
  for (size_t i = 1; i < rec.maps.size(); ++i)
    EXPECT_GE(rec.maps[i].second, rec.maps[i - 1].second) << "map " << i;
  ASSERT_EQ(id_after_restart.size(), static_cast<size_t>(kCycles));
  // (One more is possible: killed after keeping a map in the state file, before publishing it.)
  for (int c = 0; c < kCycles; ++c) {
    const uint32_t restored = id_after_restart[static_cast<size_t>(c)], before = id_before_kill[static_cast<size_t>(c)];
    EXPECT_TRUE(restored == before || restored == before + 1)
        << "cycle " << c << ": the restarted calibrator published map " << restored << " after map " << before;
  }
  // The restarted bridges reopened their devices: one more "idle" / "streaming" / "polling" per start.
  for (int i = 1; i <= 4; ++i)
    EXPECT_GE(count_of(logs + "bridge_anchor" + std::to_string(i) + ".log", "anchor" + std::to_string(i) + ": idle"),
              static_cast<size_t>(kCycles + 1));
  EXPECT_GE(count_of(logs + "bridge_tags.log", "tag1: streaming"), static_cast<size_t>(kCycles + 1));
  EXPECT_GE(count_of(logs + "bridge_tags.log", "tag2: streaming"), static_cast<size_t>(kCycles + 1));
  EXPECT_GE(count_of(logs + "bridge_tags.log", "tag3: polling"), static_cast<size_t>(kCycles + 1));

  // Fixes lost per kill: per tag, the fixes its baseline rate (measured before the first kill)
  // gives in the window [kill, recovered + 1 s], less the fixes stamped in it. Counting fixes, not
  // gaps: a starved bridge reads the 10 Hz lines late, in a burst, and loses none of them.
  const double t0 = kills.front().at;
  std::map<uint16_t, double> baseline;  // fixes per second per tag
  for (uint16_t tag : kTags) {
    const auto& s = rec.fix_stamps[tag];
    const double n =
        static_cast<double>(std::count_if(s.begin(), s.end(), [&](double x) { return x >= t0 - kBaselineS && x < t0; }));
    baseline[tag] = n / kBaselineS;
  }
  double rate = 0;  // fixes per second, all tags
  for (const auto& [tag, r] : baseline) rate += r;
  auto lost_in = [&](const Kill& k) {
    const double from = k.at, to = k.at + k.recovered_s + 1.0;
    double lost = 0;
    for (uint16_t tag : kTags) {
      const auto& s = rec.fix_stamps[tag];
      const double got = static_cast<double>(std::count_if(s.begin(), s.end(), [&](double x) { return x >= from && x < to; }));
      lost += std::max(0.0, baseline[tag] * (to - from) - got);
    }
    return lost;
  };
  std::map<std::string, std::vector<double>> lost_by_kind, down_by_kind, restart_by_kind, expected_by_kind;
  for (const Kill& k : kills) {
    lost_by_kind[k.kind].push_back(lost_in(k));
    expected_by_kind[k.kind].push_back(rate * (k.recovered_s + 1.0));
    down_by_kind[k.kind].push_back(k.recovered_s);
    restart_by_kind[k.kind].push_back(k.restart_s);
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  };
  auto max_of = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
  std::printf("baseline: %.1f fixes/s over %zu tags\n", rate, kTags.size());
  for (const auto& [kind, lost] : lost_by_kind) {
    std::printf("kill -9 %-26s x%zu: fixes lost per kill mean %.1f max %.0f (of %.1f expected per window) | restart "
                "reported after mean %.2f s max %.2f s | recovered after mean %.2f s max %.2f s\n",
                kind.c_str(), lost.size(), mean(lost), max_of(lost), mean(expected_by_kind[kind]),
                mean(restart_by_kind[kind]), max_of(restart_by_kind[kind]), mean(down_by_kind[kind]),
                max_of(down_by_kind[kind]));
    EXPECT_EQ(lost.size(), static_cast<size_t>(kCycles)) << kind;
  }
  ASSERT_GT(rate, 0.5 * static_cast<double>(kTags.size()) / kStreamPeriodS) << "the tags did not stream before the kills";
  // Calibrator and anchor bridges down: the localizer keeps the last map, the fixes go on; what
  // is lost is the machine's load (five processes starting at once), bounded by half the window.
  EXPECT_LE(mean(lost_by_kind["calibrator+anchor bridges"]), 0.5 * mean(expected_by_kind["calibrator+anchor bridges"]))
      << "fixes stopped while the calibrator was down";
  // Localizer or tag bridge down: every tag's stream for the measured restart time (backoff and
  // reaping, reported after restart_s) plus 5 s of start-up (DDS discovery; for the tag bridge the
  // PANS shell entry), per kill.
  for (size_t i = 0; i < kills.size(); ++i) {
    if (kills[i].kind == "calibrator+anchor bridges") continue;
    EXPECT_LE(lost_in(kills[i]), rate * (kills[i].restart_s + 5.0)) << kills[i].kind << " kill " << i;
  }
}

}  // namespace
