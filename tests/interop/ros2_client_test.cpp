// ROS 2 clients on Cyclone DDS (what rmw_cyclonedds_cpp runs on) against the real uwb_calibrator
// and uwb_localizer processes of build/bin, with ROS 2's topic names, type names and QoS presets:
//  - a ROS 2 default-QoS writer's START starts a calibration (status MEASURING), the client answers
//    as the bridge would with the inter-anchor round, and the calibrator publishes the map;
//  - a latched (nav2 map) reader that joins after the map was published still gets it, near the
//    truth; a ROS 2 default-QoS (volatile) reader gets nothing old and receives the next map;
//  - the localizer uses that map: tag ranges from the client give TagFix and the standard
//    geometry_msgs/PoseWithCovarianceStamped at ROS 2 default and SensorData readers, near the truth;
//  - a tf2 listener that joins late gets the anchors' frames on /tf (refreshed at tf.max_rate_hz) and
//    each tag's frame with its fixes; an RViz that joins late gets the map's markers (spheres, id
//    labels, 2-sigma covariance ellipsoids, fixed anchors apart), every field checked against the map
//    and the fixes published;
//  - which ROS 2 QoS presets match which of our endpoints, and the policy that blocks the others.
#include <gtest/gtest.h>

#include <uwb_msgs/msg/CalibrationCommand.h>
#include <uwb_msgs/msg/CalibrationStatus.h>
#include <uwb_msgs/msg/RangeArray.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cyclone_participant.hpp"
#include "cyclone_types.hpp"
#include "domains.hpp"
#include "inbox.hpp"
#include "ros2_cyclone_node.hpp"
#include "ros2_deployment.hpp"
#include "round_messages.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/topics.hpp"
#include "uwb/viz/anchor_markers.hpp"
#include "uwb/viz/covariance_ellipsoid.hpp"
#include "uwb/viz/frames.hpp"

namespace uwb::interop {
namespace {

using namespace std::chrono_literals;
namespace msg = uwb_msgs::msg;
namespace st = msg::CalibrationStatus_Constants;

using CCommand = uwb_msgs_msg_dds__CalibrationCommand_;
using CStatus = uwb_msgs_msg_dds__CalibrationStatus_;
using CRanges = uwb_msgs_msg_dds__RangeArray_;
using CMap = uwb_msgs_msg_dds__AnchorMap_;
using CFix = uwb_msgs_msg_dds__TagFix_;
using CPose = geometry_msgs_msg_dds__PoseWithCovarianceStamped_;
using CTf = tf2_msgs_msg_dds__TFMessage_;
using CMarkers = visualization_msgs_msg_dds__MarkerArray_;
using CMarker = visualization_msgs_msg_dds__Marker_;

// Already in the paper's gauge: anchor 1 at the origin, anchor 2 on +x, anchor 3 at +y.
const std::vector<Eigen::Vector3d> kTruth = {{0, 0, 0}, {8, 0, 0}, {6, 7, 0}, {-1, 6, 0}, {3, 10, 0}};
const char* const kNetwork = "rosnet";
constexpr double kRangeSigma = 0.05;  // one two-way ranging measurement, metres
constexpr uint16_t kSamplesPerPair = 5;
constexpr std::chrono::milliseconds kDiscoveryTimeout = 10s;
constexpr std::chrono::milliseconds kMatchTimeout = 5s;
constexpr std::chrono::milliseconds kStepTimeout = 5s;

std::string wire(const dds::TopicSpec& topic) { return dds::wire_topic_name(topic.ros_name); }

// The Cyclone participant knows every process before any endpoint exists: endpoints announced
// before that are only matched at the next discovery heartbeat, seconds later. It is created after
// the processes are up: its first announcements to the loopback ports then reach them, where
// otherwise the processes (whose own announcements go to multicast, which this Cyclone
// participant does not use) only find it at its next periodic one, ~8 s later.
::testing::AssertionResult discovered(const CycloneParticipant& cyclone, Ros2Deployment& deployment) {
  if (wait_until(kDiscoveryTimeout, [&] { return cyclone.discovered_participants() >= deployment.process_count(); }))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "the Cyclone participant discovered " << cyclone.discovered_participants()
                                       << " of " << deployment.process_count() << " processes within "
                                       << kDiscoveryTimeout.count() << " ms\n"
                                       << deployment.output();
}

// The endpoints of a ROS 2 node that drives a calibration, all with ROS 2's default QoS: it
// publishes START and, as the bridge would, the inter-anchor round; it watches the status.
struct CalibrationClient {
  explicit CalibrationClient(CycloneParticipant& cyclone)
      : commands(cyclone, uwb_msgs_msg_dds__CalibrationCommand__desc, wire(dds::kCalibrationCommand), RosQos::kDefault),
        rounds(cyclone, uwb_msgs_msg_dds__RangeArray__desc, wire(dds::kRanges), RosQos::kDefault),
        status(cyclone, uwb_msgs_msg_dds__CalibrationStatus__desc, wire(dds::kCalibrationStatus), RosQos::kDefault) {}

  bool matched() const {
    return commands.matched_readers() >= 1 && rounds.matched_readers() >= 1 && status.matched_writers() >= 1;
  }

  std::optional<CycloneSample<CStatus>> wait_status(uint32_t request_id, uint8_t state) {
    return take_until(status, kStepTimeout, [&](const CStatus& s) {
      if (s.request_id == request_id && s.state == st::FAILED) failure = s.message ? s.message : "";
      return s.request_id == request_id && s.state == state;
    });
  }

  // START `request_id` -> status MEASURING; the round (number `round`) -> status DONE.
  ::testing::AssertionResult calibrate(uint32_t request_id, uint32_t round, std::mt19937_64& rng) {
    msg::CalibrationCommand start;
    start.header(dds::make_header(kNetwork));
    start.command(msg::CalibrationCommand_Constants::START);
    start.request_id(request_id);
    commands.write(cyclone_copy<CCommand>(start, uwb_msgs_msg_dds__CalibrationCommand__desc));
    if (!wait_status(request_id, st::MEASURING))
      return ::testing::AssertionFailure() << "no MEASURING status for START " << request_id << " within "
                                           << kStepTimeout.count() << " ms " << failure;
    // The mean of kSamplesPerPair measurements per ordered pair, as the tiers-autocal firmware reports.
    const msg::RangeArray measured = test::inter_anchor_round(
        kTruth, round, kNetwork, kRangeSigma / std::sqrt(double{kSamplesPerPair}), kRangeSigma, kSamplesPerPair, rng);
    rounds.write(cyclone_copy<CRanges>(measured, uwb_msgs_msg_dds__RangeArray__desc));
    if (!wait_status(request_id, st::DONE))
      return ::testing::AssertionFailure() << "no DONE status for START " << request_id << " within "
                                           << kStepTimeout.count() << " ms after the round " << failure;
    return ::testing::AssertionSuccess();
  }

  CycloneWriter<CCommand> commands;
  CycloneWriter<CRanges> rounds;
  CycloneReader<CStatus> status;
  std::string failure;
};

// The map of START `request_id`: the contract's header and ids, and every anchor near the truth.
// Coordinates the gauge fixes (zero variance) must be exact; `outside` counts the free coordinates
// farther than 3 sigma of the map's own covariance from the truth, `coordinates` the free ones.
::testing::AssertionResult map_is_the_truth(const CMap& map, uint32_t request_id, int& outside, int& coordinates) {
  std::ostringstream why;
  if (map.request_id != request_id) why << "request_id " << map.request_id << ", expected " << request_id << "; ";
  if (map.header.frame_id == nullptr || std::string(map.header.frame_id) != kNetwork)
    why << "frame_id '" << (map.header.frame_id ? map.header.frame_id : "") << "', expected " << kNetwork << "; ";
  if (map.anchors._length != kTruth.size()) {
    why << map.anchors._length << " anchors, expected " << kTruth.size();
    return ::testing::AssertionFailure() << why.str();
  }
  for (uint32_t i = 0; i < map.anchors._length; ++i) {
    const auto& a = map.anchors._buffer[i];
    if (static_cast<uint32_t>(a.id) != i + 1) why << "anchor " << i << " has id " << a.id << "; ";
    const double p[3] = {a.position.x, a.position.y, a.position.z};
    for (int c = 0; c < 3; ++c) {
      const double var = a.covariance[4 * c];
      const double err = p[c] - kTruth[i][c];
      if (var == 0.0) {
        if (std::abs(err) > 1e-9) why << "anchor " << a.id << " coordinate " << c << " is gauge-fixed but off by " << err << "; ";
        continue;
      }
      ++coordinates;
      if (!(var > 0.0) || std::abs(err) > 3.0 * std::sqrt(var)) ++outside;
    }
  }
  if (!why.str().empty()) return ::testing::AssertionFailure() << why.str();
  return ::testing::AssertionSuccess();
}

// Tag ranges as a bridge streams them from a PANS tag: round 0, one range per anchor.
msg::RangeArray tag_ranges(uint16_t tag, const Eigen::Vector3d& truth, double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  msg::RangeArray ranges;
  ranges.header(dds::make_header(kNetwork));
  ranges.round(0);
  for (size_t i = 0; i < kTruth.size(); ++i) {
    msg::Range r;
    r.stamp(ranges.header().stamp());
    r.initiator(tag);
    r.responder(static_cast<uint16_t>(i + 1));
    r.kind(msg::Range_Constants::KIND_ANCHOR_TAG);
    r.distance(static_cast<float>((truth - kTruth[i]).norm() + noise(rng)));
    r.stddev(static_cast<float>(sigma));
    r.samples(1);
    ranges.ranges().push_back(r);
  }
  return ranges;
}

TEST(Ros2CycloneClient, StartCalibratesAndLatchedAndDefaultReadersGetTheMaps) {
  const int domain = test::domain::kRos2ClientCalibration;
  Ros2Deployment deployment(domain, planar_deployment_yaml(domain, kNetwork, kTruth.size(), 5.0), {true, false});
  ASSERT_TRUE(deployment.wait_until_running(kDiscoveryTimeout)) << deployment.output();
  CycloneParticipant cyclone(static_cast<uint32_t>(domain));
  ASSERT_TRUE(discovered(cyclone, deployment));
  CalibrationClient client(cyclone);
  ASSERT_TRUE(wait_until(kMatchTimeout, [&] { return client.matched(); }))
      << "ROS 2 default-QoS command writer matched " << client.commands.matched_readers() << ", round writer "
      << client.rounds.matched_readers() << ", status reader " << client.status.matched_writers() << "\n"
      << deployment.output();

  std::mt19937_64 rng(20260);
  ASSERT_TRUE(client.calibrate(21, 1, rng)) << deployment.output();

  // nav2's map subscription, created after the map was published.
  CycloneReader<CMap> latched(cyclone, uwb_msgs_msg_dds__AnchorMap__desc, wire(dds::kAnchors), RosQos::kLatched);
  std::optional<CycloneSample<CMap>> first = latched.take(kStepTimeout);
  ASSERT_TRUE(first.has_value()) << "the late " << to_string(RosQos::kLatched) << " reader (matched "
                                 << latched.matched_writers() << " writers) got no map\n" << deployment.output();
  int outside = 0;
  int coordinates = 0;
  EXPECT_TRUE(map_is_the_truth(first->get(), 21, outside, coordinates));

  // A ROS 2 default-QoS subscription: volatile, so it matches the transient-local writer but gets
  // nothing published before it joined.
  CycloneReader<CMap> volatile_reader(cyclone, uwb_msgs_msg_dds__AnchorMap__desc, wire(dds::kAnchors), RosQos::kDefault);
  ASSERT_TRUE(wait_until(kMatchTimeout, [&] { return volatile_reader.matched_writers() == 1; }))
      << "the " << to_string(RosQos::kDefault) << " map reader matched " << volatile_reader.matched_writers() << " writers";
  EXPECT_FALSE(volatile_reader.take(1s).has_value()) << "a volatile reader got a map published before it joined";

  ASSERT_TRUE(client.calibrate(22, 2, rng)) << deployment.output();
  std::optional<CycloneSample<CMap>> next = volatile_reader.take(kStepTimeout);
  ASSERT_TRUE(next.has_value()) << "the " << to_string(RosQos::kDefault) << " reader got no map after START 22\n"
                                << deployment.output();
  EXPECT_TRUE(map_is_the_truth(next->get(), 22, outside, coordinates));
  EXPECT_GT(next->get().calibration_id, first->get().calibration_id) << "calibration_id must strictly increase";
  std::optional<CycloneSample<CMap>> latched_next = latched.take(kStepTimeout);
  ASSERT_TRUE(latched_next.has_value()) << "the latched reader got no second map";
  EXPECT_EQ(latched_next->get().calibration_id, next->get().calibration_id);
  EXPECT_FALSE(volatile_reader.take(200ms).has_value()) << "one START, one map";

  // 2 x 7 free coordinates (2-D, 5 anchors, 3 fixed by the gauge): 0.27 % each beyond 3 sigma.
  EXPECT_EQ(coordinates, 14);
  EXPECT_LE(outside, 1) << "of " << coordinates << " anchor coordinates farther than 3 sigma from the truth";
  EXPECT_TRUE(deployment.stop()) << deployment.output();
}

TEST(Ros2CycloneClient, LocalizerUsesTheMapAndDefaultAndSensorDataReadersGetFixesAndPoses) {
  const int domain = test::domain::kRos2ClientLocalization;
  Ros2Deployment deployment(domain, planar_deployment_yaml(domain, kNetwork, kTruth.size(), 5.0), {true, true});
  ASSERT_TRUE(deployment.wait_until_running(kDiscoveryTimeout)) << deployment.output();
  CycloneParticipant cyclone(static_cast<uint32_t>(domain));
  ASSERT_TRUE(discovered(cyclone, deployment));
  constexpr uint16_t kTag = 0x00a3;
  const std::string pose_topic = dds::wire_topic_name(dds::tag_pose_topic(kTag));
  ASSERT_EQ(pose_topic, "rt/uwb/tags/tag_00a3/pose");
  CalibrationClient client(cyclone);
  CycloneReader<CMap> latched(cyclone, uwb_msgs_msg_dds__AnchorMap__desc, wire(dds::kAnchors), RosQos::kLatched);
  CycloneReader<CFix> fixes(cyclone, uwb_msgs_msg_dds__TagFix__desc, wire(dds::kTags), RosQos::kDefault);
  CycloneReader<CFix> fixes_best_effort(cyclone, uwb_msgs_msg_dds__TagFix__desc, wire(dds::kTags), RosQos::kSensorData);
  CycloneReader<CPose> poses(cyclone, geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc, pose_topic, RosQos::kDefault);
  CycloneReader<CPose> poses_best_effort(cyclone, geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc, pose_topic,
                                         RosQos::kSensorData);
  // Both processes read /uwb/ranges.
  ASSERT_TRUE(wait_until(kMatchTimeout, [&] {
    return client.matched() && client.rounds.matched_readers() == 2 && fixes.matched_writers() == 1 &&
           fixes_best_effort.matched_writers() == 1;
  })) << "round writer matched " << client.rounds.matched_readers() << " of 2 readers, TagFix readers "
      << fixes.matched_writers() << " and " << fixes_best_effort.matched_writers() << "\n" << deployment.output();

  std::mt19937_64 rng(4711);
  ASSERT_TRUE(client.calibrate(31, 1, rng)) << deployment.output();
  std::optional<CycloneSample<CMap>> map = latched.take(kStepTimeout);
  ASSERT_TRUE(map.has_value()) << deployment.output();
  int outside_map = 0;
  int map_coordinates = 0;
  ASSERT_TRUE(map_is_the_truth(map->get(), 31, outside_map, map_coordinates));
  const uint32_t calibration_id = map->get().calibration_id;

  // The localizer gets the map over its own transient-local reader; until then it has no fix.
  const Eigen::Vector3d truth(3.0, 4.0, 0.0);
  constexpr double kTagSigma = 0.05;
  std::vector<CycloneSample<CFix>> got;
  ASSERT_TRUE(wait_until(kStepTimeout, [&] {
    client.rounds.write(cyclone_copy<CRanges>(tag_ranges(kTag, truth, kTagSigma, rng), uwb_msgs_msg_dds__RangeArray__desc));
    std::optional<CycloneSample<CFix>> f = take_until(fixes, 50ms, [&](const CFix& x) { return x.calibration_id == calibration_id; });
    return f.has_value();
  })) << "no TagFix with the calibrated map's calibration_id " << calibration_id << "\n" << deployment.output();
  // The pose writer appears with the tag's first fix: wait for the pose readers to match it.
  ASSERT_TRUE(wait_until(kMatchTimeout, [&] { return poses.matched_writers() == 1 && poses_best_effort.matched_writers() == 1; }))
      << "pose readers matched " << poses.matched_writers() << " and " << poses_best_effort.matched_writers() << " writers";
  while (fixes.take(100ms) || fixes_best_effort.take(10ms) || poses.take(10ms) || poses_best_effort.take(10ms)) {
  }

  // One update at a time: ROS 2's default reader keeps the last 10 samples, so a client that reads
  // only after a burst of 30 updates would see only the last 10.
  constexpr int kUpdates = 30;
  std::vector<CycloneSample<CFix>> reliable_fixes, best_effort_fixes;
  std::vector<CycloneSample<CPose>> reliable_poses, best_effort_poses;
  for (int i = 0; i < kUpdates; ++i) {
    client.rounds.write(cyclone_copy<CRanges>(tag_ranges(kTag, truth, kTagSigma, rng), uwb_msgs_msg_dds__RangeArray__desc));
    if (auto f = fixes.take(kStepTimeout)) reliable_fixes.push_back(std::move(*f));
    if (auto p = poses.take(kStepTimeout)) reliable_poses.push_back(std::move(*p));
    // Best effort over loopback loses little; keep what came.
    if (auto f = fixes_best_effort.take(20ms)) best_effort_fixes.push_back(std::move(*f));
    if (auto p = poses_best_effort.take(20ms)) best_effort_poses.push_back(std::move(*p));
  }
  while (auto f = fixes_best_effort.take(100ms)) best_effort_fixes.push_back(std::move(*f));
  while (auto p = poses_best_effort.take(100ms)) best_effort_poses.push_back(std::move(*p));
  EXPECT_EQ(reliable_fixes.size(), static_cast<size_t>(kUpdates)) << "ROS 2 default-QoS TagFix reader";
  EXPECT_EQ(reliable_poses.size(), static_cast<size_t>(kUpdates)) << "ROS 2 default-QoS pose reader";
  EXPECT_GE(best_effort_fixes.size(), static_cast<size_t>(kUpdates / 2)) << "ROS 2 SensorData TagFix reader";
  EXPECT_GE(best_effort_poses.size(), static_cast<size_t>(kUpdates / 2)) << "ROS 2 SensorData pose reader";
  EXPECT_FALSE(fixes.take(200ms).has_value()) << "one fix per tag update";

  int outside = 0;
  int coordinates = 0;
  auto check_fix = [&](const CFix& f) {
    EXPECT_EQ(f.tag, kTag);
    EXPECT_EQ(f.calibration_id, calibration_id);
    EXPECT_EQ(static_cast<size_t>(f.anchors_used), kTruth.size());
    EXPECT_STREQ(f.header.frame_id, kNetwork);
    const double p[2] = {f.position.x, f.position.y};
    for (int c = 0; c < 2; ++c) {
      const double var = f.covariance[4 * c];
      EXPECT_GT(var, 0.0);
      ++coordinates;
      if (!(std::abs(p[c] - truth[c]) <= 3.0 * std::sqrt(var))) ++outside;
    }
    EXPECT_DOUBLE_EQ(f.position.z, 0.0) << "planar fix at tag_height 0";
  };
  auto check_pose = [&](const CPose& pose) {
    EXPECT_STREQ(pose.header.frame_id, kNetwork);
    const double p[2] = {pose.pose.pose.position.x, pose.pose.pose.position.y};
    for (int c = 0; c < 2; ++c) {
      const double var = pose.pose.covariance[7 * c];  // row-major 6x6: x at 0, y at 7
      EXPECT_GT(var, 0.0);
      ++coordinates;
      if (!(std::abs(p[c] - truth[c]) <= 3.0 * std::sqrt(var))) ++outside;
    }
    EXPECT_DOUBLE_EQ(pose.pose.pose.orientation.w, 1.0) << "no orientation from ranges: identity";
  };
  for (const auto& f : reliable_fixes) check_fix(f.get());
  for (const auto& f : best_effort_fixes) check_fix(f.get());
  for (const auto& p : reliable_poses) check_pose(p.get());
  for (const auto& p : best_effort_poses) check_pose(p.get());
  // Each fix is the same estimate in TagFix and in the pose: compare them by stamp.
  for (const auto& f : reliable_fixes)
    for (const auto& p : reliable_poses)
      if (f.get().header.stamp.sec == p.get().header.stamp.sec && f.get().header.stamp.nanosec == p.get().header.stamp.nanosec) {
        EXPECT_DOUBLE_EQ(f.get().position.x, p.get().pose.pose.position.x);
        EXPECT_DOUBLE_EQ(f.get().position.y, p.get().pose.pose.position.y);
      }
  // 0.27 % per coordinate beyond 3 sigma if the covariance is honest (it includes the map's).
  EXPECT_LE(outside, std::max(2, coordinates / 50)) << "of " << coordinates << " fix coordinates farther than 3 sigma";

  // The pose writer is volatile, like every writer of a volatile topic: a transient-local ROS 2
  // subscription to the pose is refused on DURABILITY (QosMatchingOfRos2PresetsWithOurEndpoints).
  CycloneEndpoint latched_pose(cyclone, geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc, pose_topic,
                               CycloneEndpoint::Kind::kReader, RosQos::kLatched);
  EXPECT_TRUE(wait_until(kMatchTimeout, [&] { return latched_pose.incompatible_count() == 1; }))
      << "a latched pose reader: matched " << latched_pose.matched() << ", refused by " << latched_pose.incompatible_count();
  EXPECT_EQ(qos_policy_name(latched_pose.last_incompatible_policy()), "DURABILITY");
  EXPECT_EQ(latched_pose.matched(), 0u);
  EXPECT_TRUE(deployment.stop()) << deployment.output();
}

std::string text_of(const char* s) { return s == nullptr ? std::string() : std::string(s); }

bool same_stamp(const builtin_interfaces_msg_dds__Time_& a, const builtin_interfaces_msg_dds__Time_& b) {
  return a.sec == b.sec && a.nanosec == b.nanosec;
}

// 2-D, anchors 1 and 2 fixed at their true positions (so the map is in the truth's frame and the
// markers show fixed and free anchors), /tf at kTfRateHz.
constexpr double kTfRateHz = 20.0;
std::string viz_deployment_yaml(int domain_id) {
  std::ostringstream yaml;
  yaml << "domain_id: " << domain_id << "\nnetwork: " << kNetwork << "\nanchors:\n";
  for (size_t i = 0; i < kTruth.size(); ++i) {
    yaml << "  - {id: " << i + 1;
    if (i < 2) yaml << ", position: [" << kTruth[i].x() << ", " << kTruth[i].y() << ", 0], fixed: true";
    yaml << "}\n";
  }
  yaml << "calibrator: {dimensions: 2, period_s: 0, round_timeout_s: 5}\n"
       << "localizer: {dimensions: 2, tag_height: 0.0}\n"
       << "tf: {anchors: true, tags: true, max_rate_hz: " << kTfRateHz << "}\n";
  return yaml.str();
}

void expect_color(const std_msgs_msg_dds__ColorRGBA_& c, const viz::Rgba& want, float alpha) {
  EXPECT_FLOAT_EQ(c.r, want.r);
  EXPECT_FLOAT_EQ(c.g, want.g);
  EXPECT_FLOAT_EQ(c.b, want.b);
  EXPECT_FLOAT_EQ(c.a, alpha);
}

// What every marker of the map carries: its namespace and id, ADD, the map's header, frame-locked,
// forever, and nothing in the fields RViz's sphere and text markers do not use.
void expect_marker_of(const CMarker& m, const char* ns, uint16_t id, int32_t type, const CMap& map) {
  namespace mk = visualization_msgs::msg::Marker_Constants;
  EXPECT_EQ(text_of(m.ns), ns);
  EXPECT_EQ(m.id, id);
  EXPECT_EQ(m.type, type);
  EXPECT_EQ(m.action, mk::ADD);
  EXPECT_EQ(text_of(m.header.frame_id), kNetwork);
  EXPECT_TRUE(same_stamp(m.header.stamp, map.header.stamp)) << "markers carry the stamp of the map they show";
  EXPECT_TRUE(m.frame_locked);
  EXPECT_EQ(m.lifetime.sec, 0);
  EXPECT_EQ(m.lifetime.nanosec, 0u);
  EXPECT_EQ(m.points._length, 0u);
  EXPECT_EQ(m.colors._length, 0u);
  EXPECT_EQ(m.uv_coordinates._length, 0u);
  EXPECT_EQ(text_of(m.texture_resource), "");
  EXPECT_EQ(text_of(m.mesh_resource), "");
  EXPECT_EQ(m.mesh_file.data._length, 0u);
  EXPECT_FALSE(m.mesh_use_embedded_materials);
}

// The ellipsoid's axes give the anchor's covariance back: R diag((scale / 4)^2) R^T (2 sigma each
// side), but for axes raised to the minimum diameter.
void expect_ellipsoid_of(const CMarker& m, const double (&covariance)[9]) {
  const auto& q = m.pose.orientation;
  const Eigen::Quaterniond rotation(q.w, q.x, q.y, q.z);
  EXPECT_NEAR(rotation.norm(), 1.0, 1e-9);
  const Eigen::Vector3d sigma = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z) / (2.0 * viz::kEllipsoidSigmas);
  const Eigen::Matrix3d shown = rotation.toRotationMatrix() * sigma.cwiseProduct(sigma).asDiagonal() *
                                rotation.toRotationMatrix().transpose();
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> published(covariance);
  const double floor_sigma = viz::kMinEllipsoidDiameterM / (2.0 * viz::kEllipsoidSigmas);
  EXPECT_LE((shown - published).cwiseAbs().maxCoeff(), floor_sigma * floor_sigma + 1e-12)
      << "ellipsoid\n" << shown << "\nanchor covariance\n" << published;
  EXPECT_GT(published.trace(), 0.0) << "a free anchor has a covariance";
}

// Per anchor of the map, in its order: the sphere, the id label, the covariance ellipsoid.
void expect_markers_show(const CMarkers& markers, const CMap& map) {
  namespace mk = visualization_msgs::msg::Marker_Constants;
  ASSERT_EQ(markers.markers._length, 3 * map.anchors._length) << "three markers per anchor, no DELETE";
  for (uint32_t i = 0; i < map.anchors._length; ++i) {
    const auto& a = map.anchors._buffer[i];
    SCOPED_TRACE("anchor " + std::to_string(a.id));
    const viz::Rgba& color = a.is_fixed ? viz::kFixedColor : viz::kFreeColor;
    EXPECT_EQ(a.is_fixed, a.id <= 2) << "anchors 1 and 2 are fixed";
    const CMarker& sphere = markers.markers._buffer[3 * i];
    expect_marker_of(sphere, viz::kAnchorNamespace, a.id, mk::SPHERE, map);
    EXPECT_EQ(sphere.pose.position.x, a.position.x);
    EXPECT_EQ(sphere.pose.position.y, a.position.y);
    EXPECT_EQ(sphere.pose.position.z, a.position.z);
    EXPECT_EQ(sphere.pose.orientation.w, 1.0);
    EXPECT_EQ(sphere.scale.x, viz::kAnchorDiameterM);
    EXPECT_EQ(sphere.scale.y, viz::kAnchorDiameterM);
    EXPECT_EQ(sphere.scale.z, viz::kAnchorDiameterM);
    expect_color(sphere.color, color, 1.0f);
    const CMarker& label = markers.markers._buffer[3 * i + 1];
    expect_marker_of(label, viz::kLabelNamespace, a.id, mk::TEXT_VIEW_FACING, map);
    EXPECT_EQ(text_of(label.text), std::to_string(a.id));
    EXPECT_EQ(label.pose.position.x, a.position.x);
    EXPECT_DOUBLE_EQ(label.pose.position.z, a.position.z + viz::kLabelLiftM);
    EXPECT_EQ(label.scale.z, viz::kLabelHeightM);
    expect_color(label.color, viz::kLabelColor, 1.0f);
    const CMarker& ellipsoid = markers.markers._buffer[3 * i + 2];
    expect_marker_of(ellipsoid, viz::kCovarianceNamespace, a.id, mk::SPHERE, map);
    EXPECT_EQ(ellipsoid.pose.position.x, a.position.x);
    EXPECT_EQ(ellipsoid.pose.position.y, a.position.y);
    expect_color(ellipsoid.color, color, viz::kCovarianceAlpha);
    if (!a.is_fixed) expect_ellipsoid_of(ellipsoid, a.covariance);
  }
}

// One transform from the map frame to `child`, at `p`, not rotated.
void expect_translation(const geometry_msgs_msg_dds__TransformStamped_& t, const std::string& child,
                        const geometry_msgs_msg_dds__Point_& p) {
  EXPECT_EQ(text_of(t.header.frame_id), kNetwork);
  EXPECT_EQ(text_of(t.child_frame_id), child);
  EXPECT_EQ(t.transform.translation.x, p.x);
  EXPECT_EQ(t.transform.translation.y, p.y);
  EXPECT_EQ(t.transform.translation.z, p.z);
  EXPECT_EQ(t.transform.rotation.x, 0.0);
  EXPECT_EQ(t.transform.rotation.y, 0.0);
  EXPECT_EQ(t.transform.rotation.z, 0.0);
  EXPECT_EQ(t.transform.rotation.w, 1.0);
}

bool is_anchor_frames(const CTf& tf) {
  return tf.transforms._length > 0 && text_of(tf.transforms._buffer[0].child_frame_id).find("/anchor_") != std::string::npos;
}

// The anchors' frames: one per anchor of the map, at its position, stamped when sent (now).
void expect_anchor_frames(const CTf& tf, const CMap& map) {
  ASSERT_EQ(tf.transforms._length, map.anchors._length);
  const double now_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  for (uint32_t i = 0; i < map.anchors._length; ++i) {
    const auto& t = tf.transforms._buffer[i];
    const auto& a = map.anchors._buffer[i];
    expect_translation(t, viz::anchor_frame(kNetwork, a.id), a.position);
    EXPECT_TRUE(same_stamp(t.header.stamp, tf.transforms._buffer[0].header.stamp));
    EXPECT_NEAR(t.header.stamp.sec + 1e-9 * t.header.stamp.nanosec, now_s, 2.0) << "stamped when sent";
  }
}

// Tag updates one at a time, spaced beyond the rate limit: each fix's frame on /tf, stamped with the
// fix, at its position, and no tag frame without its fix.
void expect_tag_frames_match_fixes(CalibrationClient& client, CycloneReader<CFix>& fixes, CycloneReader<CTf>& tf,
                                   const Ros2Deployment& deployment) {
  constexpr uint16_t kTag = 0x1a01;
  constexpr size_t kUpdates = 10;
  const Eigen::Vector3d truth(3.0, 4.0, 0.0);
  std::mt19937_64 rng(99);
  std::vector<CycloneSample<CFix>> got;
  std::vector<CycloneSample<CTf>> tag_frames;
  // Anchor frames keep coming: take what is there, for `wait` at most.
  const auto drain_tf = [&](std::chrono::milliseconds wait) {
    const auto until = std::chrono::steady_clock::now() + wait;
    do {
      while (auto f = tf.take(0ms))
        if (!is_anchor_frames(f->get())) tag_frames.push_back(std::move(*f));
      std::this_thread::sleep_for(5ms);
    } while (std::chrono::steady_clock::now() < until);
  };
  for (size_t i = 0; i < 3 * kUpdates && got.size() < kUpdates; ++i) {
    client.rounds.write(cyclone_copy<CRanges>(tag_ranges(kTag, truth, 0.05, rng), uwb_msgs_msg_dds__RangeArray__desc));
    if (auto f = fixes.take(300ms)) got.push_back(std::move(*f));
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(1500.0 / kTfRateHz)));
    drain_tf(0ms);
  }
  drain_tf(300ms);
  while (auto f = fixes.take(100ms)) got.push_back(std::move(*f));
  ASSERT_GE(got.size(), kUpdates) << deployment.output();
  EXPECT_GE(tag_frames.size(), kUpdates / 2) << "of " << got.size() << " fixes spaced 1.5 periods apart";
  EXPECT_LE(tag_frames.size(), got.size());
  for (const auto& frame : tag_frames) {
    ASSERT_EQ(frame.get().transforms._length, 1u);
    const auto& t = frame.get().transforms._buffer[0];
    const auto fix = std::find_if(got.begin(), got.end(),
                                  [&](const CycloneSample<CFix>& f) { return same_stamp(f.get().header.stamp, t.header.stamp); });
    ASSERT_NE(fix, got.end()) << "a tag frame stamped " << t.header.stamp.sec << "." << t.header.stamp.nanosec
                              << " without a fix of that stamp";
    EXPECT_EQ(fix->get().tag, kTag);
    expect_translation(t, viz::tag_frame(kNetwork, kTag), fix->get().position);
  }
}

TEST(Ros2CycloneClient, LateTfListenerAndRvizGetTheAnchorsAndTagsAsPublished) {
  const int domain = test::domain::kRos2ClientTfAndMarkers;
  Ros2Deployment deployment(domain, viz_deployment_yaml(domain), {true, true});
  ASSERT_TRUE(deployment.wait_until_running(kDiscoveryTimeout)) << deployment.output();
  CycloneParticipant cyclone(static_cast<uint32_t>(domain));
  ASSERT_TRUE(discovered(cyclone, deployment));
  CalibrationClient client(cyclone);
  CycloneReader<CFix> fixes(cyclone, uwb_msgs_msg_dds__TagFix__desc, wire(dds::kTags), RosQos::kDefault);
  ASSERT_TRUE(wait_until(kMatchTimeout, [&] {
    return client.matched() && client.rounds.matched_readers() == 2 && fixes.matched_writers() == 1;
  })) << deployment.output();
  std::mt19937_64 rng(1818);
  ASSERT_TRUE(client.calibrate(41, 1, rng)) << deployment.output();

  // Joined after the map: a latched map reader, RViz's marker subscription (transient local), a tf2 listener.
  CycloneReader<CMap> latched(cyclone, uwb_msgs_msg_dds__AnchorMap__desc, wire(dds::kAnchors), RosQos::kLatched);
  CycloneReader<CMarkers> rviz(cyclone, visualization_msgs_msg_dds__MarkerArray__desc, wire(dds::kAnchorMarkers),
                               RosQos::kLatched);
  CycloneReader<CTf> tf(cyclone, tf2_msgs_msg_dds__TFMessage__desc, wire(dds::kTf), RosQos::kTfListener);
  ASSERT_EQ(wire(dds::kTf), "rt/tf");
  ASSERT_EQ(wire(dds::kAnchorMarkers), "rt/uwb/anchors/markers");
  std::optional<CycloneSample<CMap>> map = latched.take(kStepTimeout);
  ASSERT_TRUE(map.has_value()) << deployment.output();
  std::optional<CycloneSample<CMarkers>> markers = rviz.take(kStepTimeout);
  ASSERT_TRUE(markers.has_value()) << "the late RViz (matched " << rviz.matched_writers() << " writers) got no markers\n"
                                   << deployment.output();
  expect_markers_show(markers->get(), map->get());

  // The anchors' frames come again and again (tf2 does not extrapolate), at most kTfRateHz a second.
  std::optional<CycloneSample<CTf>> frames = take_until(tf, kStepTimeout, is_anchor_frames);
  ASSERT_TRUE(frames.has_value()) << "the late tf2 listener (matched " << tf.matched_writers()
                                  << " writers) got no anchor frames\n" << deployment.output();
  expect_anchor_frames(frames->get(), map->get());
  int refreshed = 0;
  const auto second = std::chrono::steady_clock::now() + 1s;
  while (std::chrono::steady_clock::now() < second)
    if (auto f = tf.take(20ms); f && is_anchor_frames(f->get())) ++refreshed;
  EXPECT_GE(refreshed, 3) << "anchor frames in one second";
  EXPECT_LE(refreshed, static_cast<int>(kTfRateHz) + 2) << "anchor frames in one second";
  EXPECT_EQ(tf.matched_writers(), 2u) << "the calibrator's and the localizer's /tf writers";

  expect_tag_frames_match_fixes(client, fixes, tf, deployment);
  EXPECT_FALSE(rviz.take(200ms).has_value()) << "one map, one marker array";
  EXPECT_TRUE(deployment.stop()) << deployment.output();
}

// Which ROS 2 QoS presets match our processes' endpoints, and which policy blocks the others.
struct MatchCase {
  const char* what;
  const dds_topic_descriptor_t* descriptor;
  std::string wire_topic;
  CycloneEndpoint::Kind ros2_side;
  RosQos qos;
  uint32_t matched;                    // our endpoints it matches
  uint32_t incompatible;               // our endpoints that refuse it (same topic, same type)
  std::vector<uint32_t> policies;      // the policy Cyclone names for the last refusal: one of these
};

std::string describe(const MatchCase& c) {
  return std::string(c.what) + " on " + c.wire_topic + ", ROS 2 " +
         (c.ros2_side == CycloneEndpoint::Kind::kReader ? "reader " : "writer ") + to_string(c.qos);
}

TEST(Ros2CycloneClient, QosMatchingOfRos2PresetsWithOurEndpoints) {
  const int domain = test::domain::kRos2ClientQosMatching;
  Ros2Deployment deployment(domain, planar_deployment_yaml(domain, kNetwork, kTruth.size(), 5.0), {true, true});
  ASSERT_TRUE(deployment.wait_until_running(kDiscoveryTimeout)) << deployment.output();
  CycloneParticipant cyclone(static_cast<uint32_t>(domain));
  ASSERT_TRUE(discovered(cyclone, deployment));
  using K = CycloneEndpoint::Kind;
  const auto* const ranges = &uwb_msgs_msg_dds__RangeArray__desc;
  const auto* const command = &uwb_msgs_msg_dds__CalibrationCommand__desc;
  const auto* const status = &uwb_msgs_msg_dds__CalibrationStatus__desc;
  const auto* const anchors = &uwb_msgs_msg_dds__AnchorMap__desc;
  const auto* const tags = &uwb_msgs_msg_dds__TagFix__desc;
  const auto* const tf = &tf2_msgs_msg_dds__TFMessage__desc;
  const auto* const markers = &visualization_msgs_msg_dds__MarkerArray__desc;
  constexpr uint32_t R = DDS_RELIABILITY_QOS_POLICY_ID;
  constexpr uint32_t D = DDS_DURABILITY_QOS_POLICY_ID;
  const std::vector<MatchCase> cases = {
      // Our writers are all reliable: every reader matches on reliability. Transient-local writers
      // (status, map) serve volatile and transient-local readers alike ...
      {"calibrator status writer", status, wire(dds::kCalibrationStatus), K::kReader, RosQos::kDefault, 1, 0, {}},
      {"calibrator status writer", status, wire(dds::kCalibrationStatus), K::kReader, RosQos::kSensorData, 1, 0, {}},
      {"calibrator status writer", status, wire(dds::kCalibrationStatus), K::kReader, RosQos::kLatched, 1, 0, {}},
      {"calibrator map writer", anchors, wire(dds::kAnchors), K::kReader, RosQos::kDefault, 1, 0, {}},
      {"calibrator map writer", anchors, wire(dds::kAnchors), K::kReader, RosQos::kSensorData, 1, 0, {}},
      {"calibrator map writer", anchors, wire(dds::kAnchors), K::kReader, RosQos::kLatched, 1, 0, {}},
      // ... volatile writers (fixes, commands) refuse a transient-local reader: DURABILITY.
      {"localizer TagFix writer", tags, wire(dds::kTags), K::kReader, RosQos::kDefault, 1, 0, {}},
      {"localizer TagFix writer", tags, wire(dds::kTags), K::kReader, RosQos::kSensorData, 1, 0, {}},
      {"localizer TagFix writer", tags, wire(dds::kTags), K::kReader, RosQos::kLatched, 0, 1, {D}},
      {"calibrator command writer", command, wire(dds::kCalibrationCommand), K::kReader, RosQos::kDefault, 1, 0, {}},
      {"calibrator command writer", command, wire(dds::kCalibrationCommand), K::kReader, RosQos::kLatched, 0, 1, {D}},
      // tf2 listeners match both /tf writers (volatile, as tf2 expects); a transient-local /tf reader
      // is refused. RViz gets the markers with either durability, the latest map's only when latched.
      {"calibrator and localizer /tf writers", tf, wire(dds::kTf), K::kReader, RosQos::kTfListener, 2, 0, {}},
      {"calibrator and localizer /tf writers", tf, wire(dds::kTf), K::kReader, RosQos::kLatched, 0, 2, {D}},
      {"calibrator marker writer", markers, wire(dds::kAnchorMarkers), K::kReader, RosQos::kDefault, 1, 0, {}},
      {"calibrator marker writer", markers, wire(dds::kAnchorMarkers), K::kReader, RosQos::kLatched, 1, 0, {}},
      // Our readers are all reliable: a best-effort (SensorData) ROS 2 writer reaches none of them.
      {"calibrator and localizer range readers", ranges, wire(dds::kRanges), K::kWriter, RosQos::kDefault, 2, 0, {}},
      {"calibrator and localizer range readers", ranges, wire(dds::kRanges), K::kWriter, RosQos::kSensorData, 0, 2, {R}},
      {"calibrator and localizer range readers", ranges, wire(dds::kRanges), K::kWriter, RosQos::kLatched, 2, 0, {}},
      {"calibrator command reader", command, wire(dds::kCalibrationCommand), K::kWriter, RosQos::kDefault, 1, 0, {}},
      {"calibrator command reader", command, wire(dds::kCalibrationCommand), K::kWriter, RosQos::kSensorData, 0, 1, {R}},
      // The localizer's map reader is transient local (it must get the map it started after): only
      // a latched ROS 2 writer reaches it; a default-QoS one is refused on DURABILITY.
      {"localizer map reader", anchors, wire(dds::kAnchors), K::kWriter, RosQos::kDefault, 0, 1, {D}},
      {"localizer map reader", anchors, wire(dds::kAnchors), K::kWriter, RosQos::kSensorData, 0, 1, {R, D}},
      {"localizer map reader", anchors, wire(dds::kAnchors), K::kWriter, RosQos::kLatched, 1, 0, {}},
  };
  for (const MatchCase& c : cases) {
    SCOPED_TRACE(describe(c));
    // One endpoint at a time: a Cyclone reader and writer of one topic would match each other.
    CycloneEndpoint endpoint(cyclone, *c.descriptor, c.wire_topic, c.ros2_side, c.qos);
    const bool settled = wait_until(kMatchTimeout, [&] {
      return endpoint.matched() == c.matched && endpoint.incompatible_count() == c.incompatible;
    });
    EXPECT_TRUE(settled) << "matched " << endpoint.matched() << " (expected " << c.matched << "), refused by "
                         << endpoint.incompatible_count() << " (expected " << c.incompatible << "), last policy "
                         << qos_policy_name(endpoint.last_incompatible_policy());
    if (c.incompatible > 0) {
      const uint32_t policy = endpoint.last_incompatible_policy();
      bool expected_policy = false;
      for (uint32_t p : c.policies) expected_policy = expected_policy || p == policy;
      EXPECT_TRUE(expected_policy) << "refused on " << qos_policy_name(policy);
    }
    // Nothing more shows up later (a match that only looked settled).
    std::this_thread::sleep_for(100ms);
    EXPECT_EQ(endpoint.matched(), c.matched);
  }
  EXPECT_TRUE(deployment.stop()) << deployment.output();
}

}  // namespace
}  // namespace uwb::interop
