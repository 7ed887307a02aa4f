// Localizer shards (localizer.shards: 3): three real uwb_localizer processes share the tags over
// loopback DDS. Every tag update is fixed exactly once; when a shard is killed (-9) the others take
// its tags within a second, and when it comes back they hand them back.
#include <atomic>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <csignal>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "domains.hpp"
#include "process.hpp"
#include "uwb/dds/convert.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/writer.hpp"

namespace {
using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;
using Clock = std::chrono::steady_clock;
using uwb::test::eventually;

const std::vector<Eigen::Vector3d> kAnchors = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}};
constexpr int kTags = 30;
constexpr auto kPeriod = 50ms;  // each tag at 20 Hz

std::string deployment(int domain) {
  return "domain_id: " + std::to_string(domain) +
         "\nnetwork: shardnet\nanchors:\n  - id: 1\n  - id: 2\n  - id: 3\n  - id: 4\n"
         "localizer: {dimensions: 2, shards: 3}\ntf: {tags: false}\n";
}

msg::AnchorMap make_map() {
  msg::AnchorMap m;
  m.header(uwb::dds::make_header("shardnet"));
  m.calibration_id(1);
  for (size_t i = 0; i < kAnchors.size(); ++i) {
    msg::Anchor a;
    a.id(static_cast<uint16_t>(i + 1));
    a.position(uwb::dds::to_point(kAnchors[i]));
    a.covariance(uwb::dds::to_row_major(Eigen::Matrix3d::Identity() * 1e-6));
    a.is_fixed(true);
    m.anchors().push_back(a);
  }
  return m;
}

void add_tag_ranges(msg::RangeArray& ra, uint16_t tag) {
  const Eigen::Vector3d truth(2.0 + 0.2 * tag, 3.0 + 0.1 * tag, 0.0);
  for (size_t i = 0; i < kAnchors.size(); ++i) {
    msg::Range r;
    r.stamp(ra.header().stamp());
    r.initiator(tag);
    r.responder(static_cast<uint16_t>(i + 1));
    r.kind(msg::Range_Constants::KIND_ANCHOR_TAG);
    r.distance(static_cast<float>((truth - kAnchors[i]).norm()));
    r.stddev(0.05f);
    r.samples(1);
    ra.ranges().push_back(r);
  }
}

// One update: a tag's ranges with their own stamp, and when it was sent.
struct Update {
  Clock::time_point sent;
  int fixes = 0;
};
using Key = std::pair<uint16_t, int64_t>;  // tag, stamp in ns
int64_t stamp_ns(const builtin_interfaces::msg::Time& t) { return int64_t{t.sec()} * 1000000000 + t.nanosec(); }

class ShardsRun {
 public:
  explicit ShardsRun(int domain)
      : domain_(domain), dir_("localizer_shards"), cfg_(dir_.write("deploy.yaml", deployment(domain))),
        participant_(options(domain)), maps_(participant_, uwb::dds::kAnchors), ranges_(participant_, uwb::dds::kRanges),
        fixes_(participant_, uwb::dds::kTags, [this](const msg::TagFix& f) { on_fix(f); }) {
    EXPECT_TRUE(maps_.publish(make_map()));
    for (int k = 0; k < 3; ++k) start(k);
  }
  void start(int k) {
    shards_[k] = std::make_unique<uwb::test::Process>(
        "uwb_localizer", std::vector<std::string>{"--config", cfg_, "--shard", std::to_string(k)},
        dir_.file("shard" + std::to_string(k) + "_" + std::to_string(++starts_) + ".log"),
        std::map<std::string, std::string>{{"ROS_DOMAIN_ID", std::to_string(domain_)}});
  }
  void kill(int k) {
    shards_[k]->signal(SIGKILL);
    shards_[k]->wait(5s);
  }
  bool ready() { return ranges_.matched_readers() >= 3 && fixes_.matched_writers() >= 3; }
  std::string logs() const {
    std::string out;
    for (const auto& [k, p] : shards_) out += "--- shard " + std::to_string(k) + "\n" + p->output();
    return out;
  }
  const uwb::test::Process& shard(int k) const { return *shards_.at(k); }

  // One round: every tag once, one RangeArray each, but every fifth holds two tags.
  void publish_round() {
    for (int t = 1; t <= kTags; ++t) {
      msg::RangeArray ra;
      ra.header(uwb::dds::make_header("shardnet"));
      add_tag_ranges(ra, static_cast<uint16_t>(t));
      if (t % 5 == 0 && t < kTags) add_tag_ranges(ra, static_cast<uint16_t>(++t));
      {
        std::lock_guard<std::mutex> l(mutex_);
        for (const msg::Range& r : ra.ranges()) updates_[{r.initiator(), stamp_ns(ra.header().stamp())}].sent = Clock::now();
      }
      ranges_.publish(ra);
      std::this_thread::sleep_for(100us);  // distinct stamps
    }
  }
  void publish_for(Clock::duration d) {
    const auto until = Clock::now() + d;
    auto next = Clock::now();
    while (Clock::now() < until) {
      publish_round();
      next += kPeriod;
      std::this_thread::sleep_until(next);
    }
  }
  // Fixes per update sent in [from, to).
  std::map<int, int> fix_counts(Clock::time_point from, Clock::time_point to) {
    std::lock_guard<std::mutex> l(mutex_);
    std::map<int, int> counts;
    for (const auto& [key, u] : updates_)
      if (u.sent >= from && u.sent < to) ++counts[u.fixes];
    return counts;
  }
  // The last update sent in [from, to) that no shard fixed, as seconds after `from` (0: none).
  double last_unfixed_s(Clock::time_point from, Clock::time_point to) {
    std::lock_guard<std::mutex> l(mutex_);
    double last = 0.0;
    for (const auto& [key, u] : updates_)
      if (u.sent >= from && u.sent < to && u.fixes == 0)
        last = std::max(last, std::chrono::duration<double>(u.sent - from).count());
    return last;
  }
  int unknown_fixes() const { return unknown_fixes_.load(); }

 private:
  static uwb::dds::ParticipantOptions options(int domain) {
    uwb::dds::ParticipantOptions po;
    po.domain_id = domain;
    po.name = "localizer_shards_test";
    return po;
  }
  void on_fix(const msg::TagFix& f) {
    std::lock_guard<std::mutex> l(mutex_);
    auto it = updates_.find({f.tag(), stamp_ns(f.header().stamp())});
    if (it == updates_.end()) ++unknown_fixes_;
    else ++it->second.fixes;
  }

  int domain_;
  uwb::test::TempDir dir_;
  std::string cfg_;
  uwb::dds::Participant participant_;
  uwb::dds::Writer<msg::AnchorMapPubSubType> maps_;
  uwb::dds::Writer<msg::RangeArrayPubSubType> ranges_;
  std::mutex mutex_;
  std::map<Key, Update> updates_;
  std::atomic<int> unknown_fixes_{0};
  std::map<int, std::unique_ptr<uwb::test::Process>> shards_;
  int starts_ = 0;
  uwb::dds::Reader<msg::TagFixPubSubType> fixes_;  // last: calls back into the rest
};

std::string describe(const std::map<int, int>& counts) {
  std::string s;
  for (const auto& [fixes, n] : counts) s += std::to_string(n) + " updates fixed " + std::to_string(fixes) + "x; ";
  return s;
}

// Waits until all three shards have a map and every tag is fixed once (the start-up settled).
void settle(ShardsRun& run) {
  ASSERT_TRUE(eventually([&] { return run.ready(); }, 15s)) << run.logs();
  ASSERT_TRUE(eventually(
      [&] {
        const auto from = Clock::now();
        run.publish_for(500ms);
        const auto c = run.fix_counts(from, Clock::now());
        return c.size() == 1 && c.count(1) == 1;
      },
      20s))
      << run.logs();
}

TEST(LocalizerShards, EveryTagUpdateIsFixedExactlyOnce) {
  ShardsRun run(uwb::test::domain::kLocalizerShards);
  settle(run);
  const auto from = Clock::now();
  run.publish_for(3s);
  const auto to = Clock::now();
  std::this_thread::sleep_for(500ms);
  const auto counts = run.fix_counts(from, to);
  EXPECT_EQ(counts.size(), 1u) << describe(counts) << run.logs();
  EXPECT_GT(counts.count(1) ? counts.at(1) : 0, kTags * 50) << describe(counts);
  EXPECT_EQ(run.unknown_fixes(), 0);
}

TEST(LocalizerShards, AKilledShardsTagsAreTakenWithinASecondAndHandedBack) {
  ShardsRun run(uwb::test::domain::kLocalizerShardsTakeover);
  settle(run);
  const auto t0 = Clock::now();
  run.publish_for(2s);
  const auto killed = Clock::now();
  run.kill(1);
  run.publish_for(3s);
  const auto restarted = Clock::now();
  run.start(1);
  run.publish_for(4s);
  const auto end = Clock::now();
  std::this_thread::sleep_for(500ms);

  const auto before = run.fix_counts(t0, killed);
  const auto kill_window = run.fix_counts(killed, killed + 1s);
  const auto without = run.fix_counts(killed + 1s, restarted);
  // From the restart on: the process starts, discovers, gets the map, is heard, is handed its tags.
  const auto back_window = run.fix_counts(restarted, end - 1500ms);
  const auto after = run.fix_counts(end - 1500ms, end);
  const double takeover_s = run.last_unfixed_s(killed, restarted);
  std::cout << "takeover: the last update nobody fixed was sent " << takeover_s << " s after the kill\n";
  EXPECT_LT(takeover_s, 1.0);
  std::cout << "before the kill: " << describe(before) << "\nfirst second after it: " << describe(kill_window)
            << "\nwithout shard 1: " << describe(without) << "\nfrom its restart to 1.5 s before the end: "
            << describe(back_window) << "\nthe last 1.5 s: " << describe(after) << "\n";
  for (const auto* c : {&before, &without, &after})
    EXPECT_TRUE(c->size() == 1 && c->count(1) == 1) << describe(*c) << run.logs();
  // Inside the windows nothing is fixed three times (two shards at most think a tag theirs).
  EXPECT_EQ(kill_window.count(3) + back_window.count(3), 0u);
  // The hand-back, at 600 updates a second: the restarted shard serves nothing until the others
  // have heard it, then only updates stamped after their hand-over (not what the writer's
  // history gives its new reader); the others hand its tags over at once.
  const auto n = [](const std::map<int, int>& c, int fixes) { return c.count(fixes) ? c.at(fixes) : 0; };
  EXPECT_LE(n(back_window, 2), 10) << describe(back_window) << run.logs();
  EXPECT_LE(n(back_window, 0), 10) << describe(back_window) << run.logs();
  // The log says who serves what.
  const std::string survivor = run.shard(0).output() + run.shard(2).output();
  EXPECT_NE(survivor.find("taking its part of the tags of shards 1 (gone)"), std::string::npos) << survivor;
  EXPECT_NE(run.shard(1).output().find("serving with shards 0,1,2 (all)"), std::string::npos) << run.shard(1).output();
}

}  // namespace

namespace {

TEST(LocalizerShards, AShardOutsideTheDeploymentExitsTwoWithOneLine) {
  uwb::test::TempDir dir("localizer_shards_cli");
  const std::string cfg = dir.write("deploy.yaml", deployment(uwb::test::domain::kLocalizerShards));
  const auto [status, out] = uwb::test::run("uwb_localizer", {"--config", cfg, "--shard", "3"});
  EXPECT_EQ(status, 2) << out;
  EXPECT_EQ(out, "uwb_localizer: --shard 3: localizer.shards is 3, so the shard must be in 0..2\n");
}

}  // namespace
