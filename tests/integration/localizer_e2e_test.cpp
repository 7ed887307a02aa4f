// End to end: a map and tag ranges published over loopback DDS; the real uwb_localizer process
// answers with TagFix and the per-tag pose within 3 sigma of the truth, and with nothing for a tag
// seen by only 2 anchors.
#include <cmath>
#include <mutex>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <geometry_msgs/msg/PoseWithCovarianceStampedPubSubTypes.h>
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
using uwb::test::eventually;

const std::vector<Eigen::Vector3d> kAnchors = {{0, 0, 0.5}, {10, 0, 2.5}, {10, 10, 0.5}, {0, 10, 2.5}, {5, -2, 1.0}};

std::string deployment(int domain) {
  return "domain_id: " + std::to_string(domain) +
         "\nnetwork: testnet\nanchors:\n  - id: 1\n  - id: 2\n  - id: 3\n  - id: 4\n  - id: 5\n"
         "localizer:\n  dimensions: 3\n";
}

msg::AnchorMap make_map(uint32_t calibration_id) {
  msg::AnchorMap m;
  m.header(uwb::dds::make_header("testnet"));
  m.calibration_id(calibration_id);
  for (size_t i = 0; i < kAnchors.size(); ++i) {
    msg::Anchor a;
    a.id(static_cast<uint16_t>(i + 1));
    a.position(uwb::dds::to_point(kAnchors[i]));
    a.covariance(uwb::dds::to_row_major(Eigen::Matrix3d::Identity() * 1e-6));
    m.anchors().push_back(a);
  }
  return m;
}

msg::RangeArray tag_ranges(uint16_t tag, const Eigen::Vector3d& truth, size_t n_anchors, double sigma,
                           std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  msg::RangeArray ra;
  ra.header(uwb::dds::make_header("testnet"));
  ra.round(0);
  for (size_t i = 0; i < n_anchors; ++i) {
    msg::Range r;
    r.stamp(ra.header().stamp());
    r.initiator(tag);
    r.responder(static_cast<uint16_t>(i + 1));
    r.kind(msg::Range_Constants::KIND_ANCHOR_TAG);
    r.distance(static_cast<float>((truth - kAnchors[i]).norm() + noise(rng)));
    r.stddev(static_cast<float>(sigma));
    r.samples(1);
    ra.ranges().push_back(r);
  }
  return ra;
}

struct Received {
  std::mutex mutex;
  std::vector<msg::TagFix> fixes;
  std::vector<geometry_msgs::msg::PoseWithCovarianceStamped> poses;
  size_t fix_count() {
    std::lock_guard<std::mutex> l(mutex);
    return fixes.size();
  }
  size_t pose_count() {
    std::lock_guard<std::mutex> l(mutex);
    return poses.size();
  }
};

TEST(LocalizerEndToEnd, FixesWithinThreeSigmaAndNothingForTwoAnchors) {
  const int domain = uwb::test::domain::kLocalizerEndToEnd;
  uwb::test::TempDir dir("localizer_e2e");
  const std::string cfg = dir.write("deploy.yaml", deployment(domain));

  uwb::dds::ParticipantOptions po;
  po.domain_id = domain;
  po.name = "localizer_e2e_test";
  uwb::dds::Participant participant(po);
  uwb::dds::Writer<msg::AnchorMapPubSubType> maps(participant, uwb::dds::kAnchors);
  uwb::dds::Writer<msg::RangeArrayPubSubType> ranges(participant, uwb::dds::kRanges);
  // The map is published before the localizer starts: transient local must deliver it.
  ASSERT_TRUE(maps.publish(make_map(7)));

  Received rx;
  uwb::dds::Reader<msg::TagFixPubSubType> fixes(participant, uwb::dds::kTags, [&](const msg::TagFix& f) {
    std::lock_guard<std::mutex> l(rx.mutex);
    rx.fixes.push_back(f);
  });
  uwb::dds::Reader<geometry_msgs::msg::PoseWithCovarianceStampedPubSubType> poses(
      participant, uwb::dds::tag_pose_topic(0x00a3), uwb::dds::kTagPoseProfile,
      [&](const geometry_msgs::msg::PoseWithCovarianceStamped& p) {
        std::lock_guard<std::mutex> l(rx.mutex);
        rx.poses.push_back(p);
      });

  uwb::test::Process localizer("uwb_localizer", {"--config", cfg}, dir.file("localizer.log"),
                               {{"ROS_DOMAIN_ID", std::to_string(domain)}});
  ASSERT_TRUE(eventually([&] { return ranges.matched_readers() > 0 && fixes.matched_writers() > 0; }, 10s))
      << localizer.output();

  std::mt19937_64 rng(20201);
  const Eigen::Vector3d truth(3.0, 4.0, 1.2);
  const double sigma = 0.05;
  const int n = 40;
  // The localizer gets the map from transient local history: wait until fixes come back, and
  // poses too: the tag's pose writer is made after its first fix, and sends nothing until it has
  // matched a reader (publish_if_read); from the first pose received on, none is lost.
  ASSERT_TRUE(eventually(
      [&] {
        ranges.publish(tag_ranges(0x00a3, truth, 5, sigma, rng));
        return rx.fix_count() > 0 && rx.pose_count() > 0;
      },
      10s))
      << "fixes " << rx.fix_count() << " poses " << rx.pose_count() << "\n" << localizer.output();
  for (int i = 0; i < n; ++i) {
    ASSERT_TRUE(ranges.publish(tag_ranges(0x00a3, truth, 5, sigma, rng)));
    ASSERT_TRUE(ranges.publish(tag_ranges(0x00b4, truth, 2, sigma, rng)));  // 2 anchors: no fix
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_TRUE(eventually([&] { return rx.fix_count() >= static_cast<size_t>(n) && rx.pose_count() >= static_cast<size_t>(n); }, 10s))
      << "fixes " << rx.fix_count() << " poses " << rx.pose_count() << "\n"
      << localizer.output();
  std::this_thread::sleep_for(300ms);

  std::lock_guard<std::mutex> l(rx.mutex);
  int outside = 0;
  for (const msg::TagFix& f : rx.fixes) {
    EXPECT_EQ(f.tag(), 0x00a3) << "a tag seen by 2 anchors got a fix";
    EXPECT_EQ(f.calibration_id(), 7u);
    EXPECT_EQ(f.header().frame_id(), "testnet");
    EXPECT_EQ(f.anchors_used(), 5);
    const Eigen::Vector3d p = uwb::dds::to_vector(f.position());
    const Eigen::Matrix3d cov = uwb::dds::from_row_major(f.covariance());
    for (int k = 0; k < 3; ++k) {
      ASSERT_GT(cov(k, k), 0.0);
      if (std::abs(p[k] - truth[k]) > 3.0 * std::sqrt(cov(k, k))) ++outside;
    }
  }
  // 3-sigma per coordinate: 0.27 % expected outside; allow a few.
  EXPECT_LE(outside, 3) << "of " << 3 * rx.fixes.size() << " coordinates outside 3 sigma";
  for (const auto& pose : rx.poses) {
    const auto& c = pose.pose().covariance();
    EXPECT_EQ(pose.header().frame_id(), "testnet");
    EXPECT_GT(c[0], 0.0);
    EXPECT_DOUBLE_EQ(c[21], -1.0) << "orientation must be marked unknown";
    EXPECT_DOUBLE_EQ(pose.pose().pose().orientation().w(), 1.0);
    EXPECT_NEAR(pose.pose().pose().position().x(), truth.x(), 0.5);
  }
  EXPECT_EQ(localizer.stop(), 0) << localizer.output();
  EXPECT_NE(localizer.output().find("<3 anchors"), std::string::npos);
}

}  // namespace
