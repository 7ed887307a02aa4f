// The LIAS static run (tests/data/real/lias_static_pos4) through the real uwb_localizer process
// over loopback DDS: the surveyed map on /uwb/anchors, every tag update on /uwb/ranges with its
// recorded time; the TagFix coming back are scored against the truth like the library replay
// (test_lias_static): every update fixed, mean horizontal error <= 0.083 m, p95 <= 0.135 m,
// 3-sigma coverage >= 95 % per axis, and the node logs each tag's offset estimate and the anchor
// offsets it learns (AnchorOffsetLearner: on this static run they do not move the fixes, see
// test_lias_static's AnchorOffsetVariants).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "dds_replay.hpp"
#include "process.hpp"
#include "real_data.hpp"
#include "uwb/dds/convert.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/topics.hpp"
#include "domains.hpp"
#include "uwb/dds/writer.hpp"

namespace uwb::real_data {
namespace {

using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;

constexpr int kDomain = uwb::test::domain::kLocalizerRealRun;
constexpr std::uint16_t kProbeTag = 0xfffe;  // not a tag of the run
msg::AnchorMap map_of(const Run& run) {
  msg::AnchorMap m;
  m.header(dds::make_header("lias"));
  m.calibration_id(1);
  for (const auto& [id, p] : run.anchors) {
    msg::Anchor a;
    a.id(id);
    a.position(dds::to_point(p));
    a.is_fixed(true);
    m.anchors().push_back(a);
  }
  return m;
}

// The data set's localizer settings (3-D: tag_height also gives the default height prior).
std::string deployment(int dims, int domain) {
  std::string d = "domain_id: " + std::to_string(domain) + "\nnetwork: lias\nanchors:\n";
  for (int id = 1; id <= 8; ++id) d += "  - {id: " + std::to_string(id) + "}\n";
  return d + "localizer: {dimensions: " + std::to_string(dims) + ", tag_height: 0.971}\n";
}

class LiasOverDds : public ::testing::TestWithParam<int> {};

TEST_P(LiasOverDds, EveryUpdateFixedAsInTheLibraryReplay) {
  const int dims = GetParam();
  const int domain = dims == 3 ? uwb::test::domain::kLocalizerRealRun3d : kDomain;
  const real_data::Run run = load_run(std::string(UWB_REAL_DATA_DIR) + "/lias_static_pos4");
  test::TempDir dir("lias_dds");
  const std::string cfg = dir.write("deploy.yaml", deployment(dims, domain));
  dds::ParticipantOptions po;
  po.domain_id = domain;
  po.name = "lias_dds_test";
  dds::Participant participant(po);
  dds::Writer<msg::AnchorMapPubSubType> maps(participant, dds::kAnchors);
  dds::Writer<msg::RangeArrayPubSubType> ranges(participant, dds::kRanges);
  ASSERT_TRUE(maps.publish(map_of(run)));
  std::mutex mutex;
  std::map<FixKey, msg::TagFix> fixes;
  int probe_fixes = 0;
  dds::Reader<msg::TagFixPubSubType> reader(participant, dds::kTags, [&](const msg::TagFix& f) {
    std::lock_guard<std::mutex> lock(mutex);
    if (f.tag() == kProbeTag) ++probe_fixes;
    else fixes[FixKey{f.tag(), f.header().stamp().sec(), f.header().stamp().nanosec()}] = f;
  });
  test::Process localizer("uwb_localizer", {"--config", cfg}, dir.file("localizer.log"),
                          {{"ROS_DOMAIN_ID", std::to_string(domain)}});
  ASSERT_TRUE(test::eventually(
      [&] { return ranges.matched_readers() > 0 && reader.matched_writers() > 0; }, 10s))
      << localizer.output();
  // Both ends matched is not yet the whole path: the localizer's TagFix writer may match this
  // reader later than this reader matched it, and fixes written before then never come back (the
  // paced replay below would wait for them forever). A probe tag, stamped before the run, is sent
  // until one of its fixes arrives; that also proves the map (transient local) has been taken.
  TagUpdate probe = run.updates.front();
  probe.tag = kProbeTag;
  probe.stamp_s -= 100.0;
  ASSERT_TRUE(test::eventually(
      [&] {
        probe.stamp_s += 0.01;  // a new update each time (a repeated one is dropped), before the run
        ranges.publish(ranges_of(probe, "lias"));
        std::this_thread::sleep_for(50ms);
        std::lock_guard<std::mutex> lock(mutex);
        return probe_fixes > 0;
      },
      10s))
      << localizer.output();
  const auto count = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    return fixes.size();
  };
  // Paced by the fixes: the range reader keeps the last 100 samples (the topic's QoS), so on a
  // loaded machine a replay faster than the localizer would lose updates to the history, not to
  // the localizer. Never more than 50 updates ahead of the fixes.
  std::size_t sent = 0;
  for (const TagUpdate& u : run.updates) {
    ASSERT_TRUE(ranges.publish(ranges_of(u, "lias")));
    ++sent;
    if (sent > count() + 50) {
      ASSERT_TRUE(test::eventually([&] { return count() + 10 >= sent; }, 10s)) << count() << " fixes of " << sent << "\n" << localizer.output();
    }
    std::this_thread::sleep_for(300us);
  }
  EXPECT_TRUE(test::eventually([&] { return count() >= run.updates.size(); }, 20s))
      << count() << " fixes of " << run.updates.size() << "\n" << localizer.output();
  EXPECT_EQ(localizer.stop(), 0);

  std::lock_guard<std::mutex> lock(mutex);
  double sum = 0.0;
  std::vector<double> horizontal;
  int covered[3] = {0, 0, 0}, matched = 0;
  for (const TagUpdate& u : run.updates) {
    const auto it = fixes.find(key_of(u));
    if (it == fixes.end()) continue;
    ++matched;
    const Eigen::Vector3d error = dds::to_vector(it->second.position()) - u.truth;
    const Eigen::Matrix3d cov = dds::from_row_major(it->second.covariance());
    sum += error.head<2>().norm();
    horizontal.push_back(error.head<2>().norm());
    for (int k = 0; k < dims; ++k) covered[k] += std::fabs(error[k]) <= 3.0 * std::sqrt(cov(k, k));
  }
  const double n = std::max(1, matched);
  std::sort(horizontal.begin(), horizontal.end());
  const auto quantile = [&](double q) {
    return horizontal.empty() ? NAN : horizontal[static_cast<std::size_t>(q * (horizontal.size() - 1) + 0.5)];
  };
  std::printf("[lias dds] %d-D uwb_localizer: %d of %zu updates fixed, horizontal mean %.4f median "
              "%.4f p95 %.4f m, 3-sigma coverage x %.1f %% y %.1f %% z %.1f %%\n",
              dims, matched, run.updates.size(), sum / n, quantile(0.5), quantile(0.95),
              100.0 * covered[0] / n, 100.0 * covered[1] / n, dims == 3 ? 100.0 * covered[2] / n : 0.0);
  EXPECT_EQ(matched, static_cast<int>(run.updates.size()));
  EXPECT_LE(sum / n, 0.083);
  EXPECT_LE(quantile(0.95), 0.135);
  for (int k = 0; k < dims; ++k) EXPECT_GE(covered[k], 0.95 * n) << "axis " << k;
  EXPECT_NE(localizer.output().find("range offset"), std::string::npos) << localizer.output();
  EXPECT_NE(localizer.output().find("learnt anchor range offsets"), std::string::npos) << localizer.output();
}

INSTANTIATE_TEST_SUITE_P(Dimensions, LiasOverDds, ::testing::Values(2, 3));

}  // namespace
}  // namespace uwb::real_data
