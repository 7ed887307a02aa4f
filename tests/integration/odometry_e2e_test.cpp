// End to end: odometry between calibrations, through the real uwb_calibrator and uwb_localizer.
//
// The calibrator takes one nav_msgs/msg/Odometry per anchor robot (anchors[].odometry_topic). At
// rest it asks for nothing (period_s 0); when the robots report motion, the propagated anchor
// uncertainty passes calibrator.odometry.trigger_sigma_m and it requests a round itself (START,
// request_id 0). After the second calibration the heading of the odometry is known, so further
// motion moves the anchors of the map it publishes on /uwb/anchors/propagated: those follow the
// true anchors far closer than the stale map. The localizer fixes tags against the propagated map,
// and ignores a propagated map older than the calibration in use.
#include <cmath>
#include <memory>
#include <mutex>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "domains.hpp"
#include "process.hpp"
#include "round_messages.hpp"
#include "uwb/dds/convert.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/writer.hpp"

namespace {
using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;
using uwb::test::eventually;

constexpr const char* kNet = "odonet";

// In the paper's gauge already (anchor 1 at the origin, 2 on +x, 3 at +y), and the odometry frame
// is this same frame, so the heading the calibrator estimates is 0.
const std::vector<Eigen::Vector3d> kStart = {{0, 0, 0}, {8, 0, 0}, {8, 6, 0}, {0, 6, 0}};

std::string deployment(int domain) {
  std::string d = "domain_id: " + std::to_string(domain) + "\nnetwork: " + kNet + "\nanchors:\n";
  for (int i = 1; i <= 4; ++i)
    d += "  - {id: " + std::to_string(i) + ", odometry_topic: /robot" + std::to_string(i) + "/odom}\n";
  d += "calibrator:\n  dimensions: 2\n  period_s: 0\n  round_timeout_s: 5\n"
       "  odometry: {trigger_sigma_m: 0.12, publish_period_s: 0.05, min_interval_s: 0.5}\n"
       "localizer:\n  dimensions: 2\n  tag_height: 0.0\n";
  return d;
}

std::map<std::string, std::string> env(int domain) { return {{"ROS_DOMAIN_ID", std::to_string(domain)}}; }

nav_msgs::msg::Odometry odometry(const Eigen::Vector3d& p) {
  nav_msgs::msg::Odometry o;
  o.header(uwb::dds::make_header("odom"));
  o.child_frame_id("base_link");
  o.pose().pose().position().x(p.x());
  o.pose().pose().position().y(p.y());
  o.pose().pose().orientation().w(1.0);
  return o;  // zero covariance, as many drivers publish: the calibrator floors it
}

template <typename T>
struct Log {
  std::mutex mutex;
  std::vector<T> items;
  void add(const T& t) {
    std::lock_guard<std::mutex> l(mutex);
    items.push_back(t);
  }
  std::vector<T> snapshot() {
    std::lock_guard<std::mutex> l(mutex);
    return items;
  }
};

struct Harness {
  explicit Harness(int domain)
      : participant([&] {
          uwb::dds::ParticipantOptions o;
          o.domain_id = domain;
          o.name = "odometry_e2e_test";
          return o;
        }()),
        rounds(participant, uwb::dds::kRanges),
        maps(participant, uwb::dds::kAnchors, [this](const msg::AnchorMap& m) { map_log.add(m); }),
        propagated(participant, uwb::dds::kAnchorsPropagated,
                   [this](const msg::AnchorMap& m) { propagated_log.add(m); }),
        commands(participant, uwb::dds::kCalibrationCommand,
                 [this](const msg::CalibrationCommand& c) { command_log.add(c); }) {
    for (int i = 1; i <= 4; ++i)  // ROS 2 default QoS for odometry: reliable, volatile
      odom.push_back(std::make_unique<uwb::dds::Writer<nav_msgs::msg::OdometryPubSubType>>(
          participant, "/robot" + std::to_string(i) + "/odom", "tags"));
  }

  void send_odometry(const std::vector<Eigen::Vector3d>& truth) {
    for (size_t i = 0; i < truth.size(); ++i) odom[i]->publish(odometry(truth[i]));
  }
  size_t starts() {
    size_t n = 0;
    for (const auto& c : command_log.snapshot())
      if (c.command() == msg::CalibrationCommand_Constants::START && c.request_id() == 0) ++n;
    return n;
  }

  Log<msg::AnchorMap> map_log, propagated_log;
  Log<msg::CalibrationCommand> command_log;
  uwb::dds::Participant participant;
  uwb::dds::Writer<msg::RangeArrayPubSubType> rounds;
  uwb::dds::Reader<msg::AnchorMapPubSubType> maps;
  uwb::dds::Reader<msg::AnchorMapPubSubType> propagated;
  uwb::dds::Reader<msg::CalibrationCommandPubSubType> commands;
  std::vector<std::unique_ptr<uwb::dds::Writer<nav_msgs::msg::OdometryPubSubType>>> odom;
};

Eigen::Vector3d position_of(const msg::AnchorMap& m, uint16_t id) {
  for (const auto& a : m.anchors())
    if (a.id() == id) return uwb::dds::to_vector(a.position());
  ADD_FAILURE() << "anchor " << id << " not in map " << m.calibration_id();
  return Eigen::Vector3d::Constant(NAN);
}

TEST(OdometryEndToEnd, MotionTriggersARoundAndThePropagatedMapFollowsTheAnchors) {
  const int domain = uwb::test::domain::kOdometry;
  uwb::test::TempDir dir("odo_e2e");
  Harness h(domain);
  uwb::test::Process cal("uwb_calibrator", {"--config", dir.write("d.yaml", deployment(domain))},
                         dir.file("cal.log"), env(domain));
  ASSERT_TRUE(eventually(
      [&] {
        for (auto& w : h.odom)
          if (w->matched_readers() == 0) return false;
        return h.rounds.matched_readers() > 0 && h.maps.matched_writers() > 0;
      },
      10s))
      << cal.output();

  std::mt19937_64 rng(11);
  std::vector<Eigen::Vector3d> truth = kStart;
  h.send_odometry(truth);
  ASSERT_TRUE(h.rounds.publish(uwb::test::inter_anchor_round(truth, 1, kNet, 0.01, 0.02, 5, rng)));
  ASSERT_TRUE(eventually([&] { return h.map_log.snapshot().size() == 1; }, 5s)) << cal.output();

  // At rest: odometry keeps coming, the uncertainty stays at its floor, nothing is requested.
  for (int k = 0; k < 15; ++k) {
    h.send_odometry(truth);
    std::this_thread::sleep_for(100ms);
  }
  EXPECT_EQ(h.starts(), 0u) << cal.output();

  // Robots 3 and 4 drive 0.43 m: the heading of their odometry is not known yet, so the map
  // cannot follow, and the uncertainty (|D|/sqrt 2 = 0.30 m) passes the 0.12 m trigger.
  const Eigen::Vector3d step(0.05, 0.02, 0.0);
  for (int k = 0; k < 8; ++k) {
    truth[2] += step;
    truth[3] += step;
    h.send_odometry(truth);
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(eventually([&] { return h.starts() >= 1; }, 3s)) << "no round requested\n" << cal.output();
  ASSERT_TRUE(h.rounds.publish(uwb::test::inter_anchor_round(truth, 2, kNet, 0.01, 0.02, 5, rng)));
  ASSERT_TRUE(eventually([&] { return h.map_log.snapshot().size() == 2; }, 5s)) << cal.output();
  const msg::AnchorMap second = h.map_log.snapshot().back();
  EXPECT_GT(second.calibration_id(), h.map_log.snapshot().front().calibration_id());

  // Now the heading is known: 0.11 m more of motion moves the propagated anchors with the robots.
  const Eigen::Vector3d small(0.02, 0.01, 0.0);
  for (int k = 0; k < 5; ++k) {
    truth[2] += small;
    truth[3] += small;
    h.send_odometry(truth);
    std::this_thread::sleep_for(50ms);
  }
  const double stale = (5.0 * small).norm();
  ASSERT_TRUE(eventually(
      [&] {
        const auto p = h.propagated_log.snapshot();
        if (p.empty() || p.back().calibration_id() != second.calibration_id()) return false;
        return (position_of(p.back(), 3) - truth[2]).norm() < 0.4 * stale &&
               (position_of(p.back(), 4) - truth[3]).norm() < 0.4 * stale;
      },
      3s))
      << "stale error " << stale << " m; propagated anchor 3 at "
      << (h.propagated_log.snapshot().empty() ? Eigen::Vector3d::Zero()
                                              : position_of(h.propagated_log.snapshot().back(), 3))
             .transpose()
      << ", truth " << truth[2].transpose() << "\n"
      << cal.output();
  for (const uint16_t id : {3, 4})
    EXPECT_GT((position_of(second, id) - truth[id - 1]).norm(), 0.9 * stale) << "the stale map did not move";
  // With the heading known that motion is well within the trigger: no further round.
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(h.starts(), 1u) << cal.output();
}

msg::AnchorMap map_of(const std::vector<Eigen::Vector3d>& anchors, uint32_t calibration_id) {
  msg::AnchorMap m;
  m.header(uwb::dds::make_header(kNet));
  m.calibration_id(calibration_id);
  for (size_t i = 0; i < anchors.size(); ++i) {
    msg::Anchor a;
    a.id(static_cast<uint16_t>(i + 1));
    a.position(uwb::dds::to_point(anchors[i]));
    a.covariance(uwb::dds::to_row_major(Eigen::Matrix3d::Identity() * 1e-4));
    m.anchors().push_back(a);
  }
  return m;
}

msg::RangeArray tag_ranges(uint16_t tag, const Eigen::Vector3d& position, const std::vector<Eigen::Vector3d>& anchors) {
  msg::RangeArray ra;
  ra.header(uwb::dds::make_header(kNet));
  for (size_t i = 0; i < anchors.size(); ++i) {
    msg::Range r;
    r.stamp(ra.header().stamp());
    r.initiator(tag);
    r.responder(static_cast<uint16_t>(i + 1));
    r.kind(msg::Range_Constants::KIND_ANCHOR_TAG);
    r.distance(static_cast<float>((position - anchors[i]).norm()));
    r.stddev(0.02f);
    ra.ranges().push_back(r);
  }
  return ra;
}

TEST(OdometryEndToEnd, LocalizerFixesAgainstThePropagatedMapAndIgnoresAnOlderOne) {
  const int domain = uwb::test::domain::kOdometryLocalizer;
  uwb::test::TempDir dir("odo_loc");
  uwb::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "odometry_localizer_test";
  uwb::dds::Participant participant(o);
  uwb::dds::Writer<msg::AnchorMapPubSubType> maps(participant, uwb::dds::kAnchors);
  uwb::dds::Writer<msg::AnchorMapPubSubType> propagated(participant, uwb::dds::kAnchorsPropagated);
  uwb::dds::Writer<msg::RangeArrayPubSubType> ranges(participant, uwb::dds::kRanges);
  Log<msg::TagFix> fixes;
  uwb::dds::Reader<msg::TagFixPubSubType> fix_reader(participant, uwb::dds::kTags,
                                                     [&](const msg::TagFix& f) { fixes.add(f); });
  uwb::test::Process loc("uwb_localizer", {"--config", dir.write("d.yaml", deployment(domain))},
                         dir.file("loc.log"), env(domain));
  ASSERT_TRUE(eventually(
      [&] {
        return maps.matched_readers() > 0 && propagated.matched_readers() > 0 && ranges.matched_readers() > 0 &&
               fix_reader.matched_writers() > 0;
      },
      10s))
      << loc.output();

  // The anchors moved 0.6 m since calibration 5; the propagated map of calibration 5 knows it.
  std::vector<Eigen::Vector3d> now = kStart;
  now[2] += Eigen::Vector3d(0.6, 0.0, 0.0);
  now[3] += Eigen::Vector3d(0.6, 0.0, 0.0);
  const Eigen::Vector3d tag(4.0, 3.0, 0.0);
  const auto fix_error_after = [&](const std::function<void()>& publish) {
    publish();
    std::this_thread::sleep_for(300ms);  // both topics are reliable; let the map land first
    const size_t before = fixes.snapshot().size();
    EXPECT_TRUE(ranges.publish(tag_ranges(0x00A1, tag, now)));
    EXPECT_TRUE(eventually([&] { return fixes.snapshot().size() > before; }, 3s)) << loc.output();
    const auto f = fixes.snapshot().back();
    return (uwb::dds::to_vector(f.position()) - tag).head<2>().norm();
  };
  const double stale = fix_error_after([&] { maps.publish(map_of(kStart, 5)); });
  const double fresh = fix_error_after([&] { propagated.publish(map_of(now, 5)); });
  // A propagated map of calibration 4 arriving late: ignored, the fix stays on the newer one.
  const double late = fix_error_after([&] { propagated.publish(map_of(kStart, 4)); });
  EXPECT_GT(stale, 0.1) << "the stale map should misplace the tag";
  EXPECT_LT(fresh, 0.01);
  EXPECT_LT(late, 0.01) << "a propagated map older than the calibration in use was taken";
}

}  // namespace
