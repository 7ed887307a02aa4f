// The thin DDS layer: entities come from the XML profiles with the contract's QoS, samples
// round-trip, transient local reaches late joiners, topics are shared between nodes.
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <geometry_msgs/msg/PoseWithCovarianceStampedPubSubTypes.h>
#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <tf2_msgs/msg/TFMessagePubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>
#include <visualization_msgs/msg/MarkerArrayPubSubTypes.h>

#include "domains.hpp"
#include "process.hpp"
#include "uwb/dds/diagnostics.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/topics.hpp"
#include "uwb/dds/writer.hpp"

namespace {
using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
namespace msg = uwb_msgs::msg;
using eprosima::fastrtps::types::ReturnCode_t;

uwb::dds::ParticipantOptions options() {
  uwb::dds::ParticipantOptions o;
  o.domain_id = uwb::test::domain::kDdsLayer;
  o.name = "dds_layer_test";
  return o;
}

struct Expected {
  fdds::DurabilityQosPolicyKind durability;
  int32_t depth;
};

template <typename T>
void expect_writer_qos(uwb::dds::Participant& p, const uwb::dds::TopicSpec& spec, Expected e) {
  uwb::dds::Writer<T> w(p, spec);
  const fdds::DataWriterQos q = w.raw()->get_qos();
  EXPECT_EQ(q.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS) << spec.ros_name;
  EXPECT_EQ(q.durability().kind, e.durability) << spec.ros_name;
  EXPECT_EQ(q.history().kind, fdds::KEEP_LAST_HISTORY_QOS) << spec.ros_name;
  EXPECT_EQ(q.history().depth, e.depth) << spec.ros_name;
  EXPECT_EQ(w.raw()->get_topic()->get_name(), uwb::dds::wire_topic_name(spec.ros_name));
}

TEST(DdsLayer, WireNames) {
  EXPECT_EQ(uwb::dds::wire_topic_name("/uwb/anchors"), "rt/uwb/anchors");
  EXPECT_EQ(uwb::dds::tag_pose_topic(0x00A3), "/uwb/tags/tag_00a3/pose");
  msg::AnchorMapPubSubType t;
  EXPECT_STREQ(t.getName(), "uwb_msgs::msg::dds_::AnchorMap_");
  msg::RangeArrayPubSubType r;
  EXPECT_STREQ(r.getName(), "uwb_msgs::msg::dds_::RangeArray_");
  EXPECT_FALSE(t.m_isGetKeyDefined) << "types must be unkeyed";
}

TEST(DdsLayer, WritersHaveTheContractsQos) {
  uwb::dds::Participant p(options());
  expect_writer_qos<msg::RangeArrayPubSubType>(p, uwb::dds::kRanges, {fdds::VOLATILE_DURABILITY_QOS, 100});
  expect_writer_qos<msg::CalibrationCommandPubSubType>(p, uwb::dds::kCalibrationCommand,
                                                       {fdds::VOLATILE_DURABILITY_QOS, 10});
  expect_writer_qos<msg::CalibrationStatusPubSubType>(p, uwb::dds::kCalibrationStatus,
                                                      {fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 1});
  expect_writer_qos<msg::AnchorMapPubSubType>(p, uwb::dds::kAnchors, {fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 1});
  expect_writer_qos<msg::TagFixPubSubType>(p, uwb::dds::kTags, {fdds::VOLATILE_DURABILITY_QOS, 100});
  // tf2 listeners' QoS; markers latched for a late RViz.
  expect_writer_qos<tf2_msgs::msg::TFMessagePubSubType>(p, uwb::dds::kTf, {fdds::VOLATILE_DURABILITY_QOS, 100});
  expect_writer_qos<visualization_msgs::msg::MarkerArrayPubSubType>(p, uwb::dds::kAnchorMarkers,
                                                                    {fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 1});
  EXPECT_EQ(uwb::dds::wire_topic_name(uwb::dds::kTf.ros_name), "rt/tf");
  tf2_msgs::msg::TFMessagePubSubType tf;
  EXPECT_STREQ(tf.getName(), "tf2_msgs::msg::dds_::TFMessage_");
  visualization_msgs::msg::MarkerArrayPubSubType markers;
  EXPECT_STREQ(markers.getName(), "visualization_msgs::msg::dds_::MarkerArray_");
}

// An application that attaches our nodes may have rt/tf already (its own tf2 broadcaster): a node's
// writer shares that topic and leaves it to the application; a topic of another type is refused.
TEST(DdsLayer, AnApplicationsOwnTopicOfTheSameTypeIsSharedAndLeftToIt) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* app = factory->create_participant(uwb::test::domain::kDdsLayer, fdds::PARTICIPANT_QOS_DEFAULT);
  ASSERT_NE(app, nullptr);
  fdds::TypeSupport type(new tf2_msgs::msg::TFMessagePubSubType());
  ASSERT_EQ(type.register_type(app), ReturnCode_t::RETCODE_OK);
  fdds::Topic* theirs = app->create_topic("rt/tf", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(theirs, nullptr);
  fdds::Topic* other = app->create_topic("rt/uwb/anchors/markers", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(other, nullptr);
  {
    uwb::dds::Participant attached(app);
    uwb::dds::Writer<tf2_msgs::msg::TFMessagePubSubType> writer(attached, uwb::dds::kTf);
    EXPECT_EQ(writer.raw()->get_topic(), theirs);
    tf2_msgs::msg::TFMessage m;
    m.transforms().resize(1);
    EXPECT_TRUE(writer.publish(m));
    try {
      uwb::dds::Writer<visualization_msgs::msg::MarkerArrayPubSubType> markers(attached, uwb::dds::kAnchorMarkers);
      ADD_FAILURE() << "a writer on the application's topic of another type";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("cannot create topic rt/uwb/anchors/markers"), std::string::npos) << e.what();
    }
  }
  EXPECT_NE(app->lookup_topicdescription("rt/tf"), nullptr) << "the application's topic stays";
  EXPECT_EQ(app->delete_topic(theirs), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(app->delete_topic(other), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(factory->delete_participant(app), ReturnCode_t::RETCODE_OK);
}

// More markers than fastddsgen's bound of 100 elements per sequence (100 anchors: 300 markers,
// about 50 kB) still go out whole.
TEST(DdsLayer, MarkerArraysBeyondTheGeneratedBoundGoOutWhole) {
  uwb::dds::Participant p(options());
  uwb::dds::Writer<visualization_msgs::msg::MarkerArrayPubSubType> w(p, uwb::dds::kAnchorMarkers);
  visualization_msgs::msg::MarkerArray sent;
  sent.markers().resize(300);
  for (size_t i = 0; i < sent.markers().size(); ++i) {
    sent.markers()[i].id(static_cast<int32_t>(i));
    sent.markers()[i].ns("anchor_covariance");
    sent.markers()[i].header().frame_id("site1");
  }
  ASSERT_TRUE(w.publish(sent));
  std::mutex mu;
  std::vector<size_t> got;
  uwb::dds::Reader<visualization_msgs::msg::MarkerArrayPubSubType> r(
      p, uwb::dds::kAnchorMarkers, [&](const visualization_msgs::msg::MarkerArray& m) {
        std::lock_guard<std::mutex> l(mu);
        got.push_back(m.markers().size());
        if (m.markers().size() == 300) {
          EXPECT_EQ(m.markers()[299].id(), 299);
        }
      });
  ASSERT_TRUE(uwb::test::eventually(
      [&] {
        std::lock_guard<std::mutex> l(mu);
        return !got.empty();
      },
      5s));
  std::lock_guard<std::mutex> l(mu);
  EXPECT_EQ(got.front(), 300u);
}

TEST(DdsLayer, TransientLocalWritersHeartbeatFastForLateJoiners) {
  uwb::dds::Participant p(options());
  uwb::dds::Writer<msg::AnchorMapPubSubType> w(p, uwb::dds::kAnchors);
  const auto hb = w.raw()->get_qos().reliable_writer_qos().times.heartbeatPeriod;
  EXPECT_EQ(hb.seconds, 0);
  EXPECT_NEAR(hb.nanosec, 200000000u, 1000u);
}

// Fast DDS 2.9's reliable writer re-arms each matched reader's NACK suppression timer with every
// sample; at its default 0 the timer has fired by the next sample, so every sample woke the writer's
// event thread (issue #27: a third of the localizer's CPU at 10 000 fixes/s). The high-rate
// writers keep it armed for a few milliseconds instead; the others keep Fast DDS's default.
constexpr uint32_t kHighRateNackSuppressionNs = 5000000;  // qos/uwb_profiles.xml

template <typename T>
eprosima::fastrtps::Duration_t nack_suppression(uwb::dds::Participant& p, const uwb::dds::TopicSpec& spec) {
  uwb::dds::Writer<T> w(p, spec);
  return w.raw()->get_qos().reliable_writer_qos().times.nackSupressionDuration;
}

TEST(DdsLayer, HighRateWritersSuppressNacksForAFewMilliseconds) {
  uwb::dds::Participant p(options());
  for (const auto& d : {nack_suppression<msg::RangeArrayPubSubType>(p, uwb::dds::kRanges),
                        nack_suppression<msg::TagFixPubSubType>(p, uwb::dds::kTags),
                        nack_suppression<tf2_msgs::msg::TFMessagePubSubType>(p, uwb::dds::kTf)}) {
    EXPECT_EQ(d.seconds, 0);
    EXPECT_NEAR(d.nanosec, kHighRateNackSuppressionNs, 1000u);
  }
  uwb::dds::Writer<geometry_msgs::msg::PoseWithCovarianceStampedPubSubType> pose(
      p, uwb::dds::tag_pose_topic(0x1234), uwb::dds::kTagPoseProfile);
  EXPECT_NEAR(pose.raw()->get_qos().reliable_writer_qos().times.nackSupressionDuration.nanosec,
              kHighRateNackSuppressionNs, 1000u);
  const eprosima::fastrtps::Duration_t low_rate = nack_suppression<msg::AnchorMapPubSubType>(p, uwb::dds::kAnchors);
  EXPECT_EQ(low_rate.seconds, 0);
  EXPECT_EQ(low_rate.nanosec, 0u);
}

// The transports of a participant of `profile` ("" = none named): "UDPv4", "UDPv4 127.0.0.1"
// (white-listed addresses), "SHM"; "builtin" when Fast DDS's own (shared memory + UDPv4) apply.
std::vector<std::string> transports_of(const std::string& profile) {
  uwb::dds::ParticipantOptions o = options();
  o.participant_profile = profile;
  uwb::dds::Participant p(o);
  const auto qos = p.get()->get_qos();
  std::vector<std::string> names;
  if (qos.transport().use_builtin_transports) names.push_back("builtin");
  for (const auto& t : qos.transport().user_transports) {
    if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      std::string name = "UDPv4";
      for (const auto& address : udp->interfaceWhiteList) name += " " + address;
      names.push_back(name);
    } else if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) {
      names.push_back("SHM");
    } else {
      names.push_back("other");
    }
  }
  return names;
}

// No shared memory unless asked for: Fast DDS 2.9's does not survive a peer's kill -9 and restart
// (tests/faults/kill_test.cpp), nor containers without a shared /dev/shm (tests/deploy).
TEST(DdsLayer, ParticipantProfilesChooseTheirTransports) {
  using V = std::vector<std::string>;
  EXPECT_EQ(transports_of(""), V{"UDPv4"});
  EXPECT_EQ(transports_of("uwb_participant"), V{"UDPv4"});
  EXPECT_EQ(transports_of("udp_only"), V{"UDPv4"});
  EXPECT_EQ(transports_of("localhost_only"), V{"UDPv4 127.0.0.1"});
  EXPECT_EQ(transports_of("shared_memory"), (V{"SHM", "UDPv4"}));
}

TEST(DdsLayer, TransientLocalReachesALateReaderAndTopicsAreShared) {
  uwb::dds::Participant p(options());
  uwb::dds::Writer<msg::AnchorMapPubSubType> w(p, uwb::dds::kAnchors);
  msg::AnchorMap m;
  m.calibration_id(41);
  ASSERT_TRUE(w.publish(m));
  m.calibration_id(42);
  ASSERT_TRUE(w.publish(m));
  std::mutex mu;
  std::vector<uint32_t> got;
  // Same participant, same topic: the topic is shared, not created twice.
  uwb::dds::Reader<msg::AnchorMapPubSubType> r(p, uwb::dds::kAnchors, [&](const msg::AnchorMap& x) {
    std::lock_guard<std::mutex> l(mu);
    got.push_back(x.calibration_id());
  });
  ASSERT_TRUE(uwb::test::eventually(
      [&] {
        std::lock_guard<std::mutex> l(mu);
        return !got.empty();
      },
      5s));
  std::this_thread::sleep_for(100ms);
  std::lock_guard<std::mutex> l(mu);
  ASSERT_EQ(got.size(), 1u) << "keep last 1: only the newest map";
  EXPECT_EQ(got[0], 42u);
}

TEST(DdsLayer, AHandlerThatBlocksDoesNotLoseReliableSamples) {
  uwb::dds::Participant p(options());
  std::atomic<int> count{0};
  uwb::dds::Reader<msg::RangeArrayPubSubType> r(p, uwb::dds::kRanges, [&](const msg::RangeArray&) {
    std::this_thread::sleep_for(1ms);
    ++count;
  });
  uwb::dds::Writer<msg::RangeArrayPubSubType> w(p, uwb::dds::kRanges);
  ASSERT_TRUE(uwb::test::eventually([&] { return w.matched_readers() == 1; }, 5s));
  for (int i = 0; i < 50; ++i) {
    msg::RangeArray a;
    a.round(static_cast<uint32_t>(i + 1));
    ASSERT_TRUE(w.publish(a));
  }
  EXPECT_TRUE(uwb::test::eventually([&] { return count.load() == 50; }, 5s)) << count.load();
}

TEST(DdsLayer, AReaderInTheListenerGetsEverySampleInOrderOneAtATime) {
  uwb::dds::Participant p(options());
  std::atomic<int> inside{0}, overlaps{0};
  std::mutex mu;
  std::vector<uint32_t> rounds;
  uwb::dds::Reader<msg::RangeArrayPubSubType> r(
      p, uwb::dds::kRanges,
      [&](const msg::RangeArray& a) {
        if (inside.fetch_add(1) != 0) ++overlaps;
        {
          std::lock_guard<std::mutex> l(mu);
          rounds.push_back(a.round());
        }
        inside.fetch_sub(1);
      },
      uwb::dds::Delivery::InListener);
  uwb::dds::Writer<msg::RangeArrayPubSubType> w(p, uwb::dds::kRanges);
  ASSERT_TRUE(uwb::test::eventually([&] { return w.matched_readers() == 1; }, 5s));
  for (uint32_t i = 1; i <= 50; ++i) {
    msg::RangeArray a;
    a.round(i);
    a.ranges().resize(i % 7);  // the reused message shrinks and grows
    ASSERT_TRUE(w.publish(a));
  }
  ASSERT_TRUE(uwb::test::eventually([&] { return r.received() == 50; }, 5s)) << r.received();
  std::lock_guard<std::mutex> l(mu);
  ASSERT_EQ(rounds.size(), 50u);
  for (uint32_t i = 0; i < 50; ++i) EXPECT_EQ(rounds[i], i + 1);
  EXPECT_EQ(overlaps.load(), 0);
}

TEST(DdsLayer, AReaderInTheListenerReachesLateForTransientLocal) {
  uwb::dds::Participant p(options());
  uwb::dds::Writer<msg::AnchorMapPubSubType> w(p, uwb::dds::kAnchors);
  msg::AnchorMap m;
  m.calibration_id(7);
  ASSERT_TRUE(w.publish(m));
  std::atomic<uint32_t> got{0};
  uwb::dds::Reader<msg::AnchorMapPubSubType> r(
      p, uwb::dds::kAnchors, [&](const msg::AnchorMap& x) { got = x.calibration_id(); },
      uwb::dds::Delivery::InListener);
  EXPECT_TRUE(uwb::test::eventually([&] { return got.load() == 7u; }, 5s));
}

TEST(DdsLayer, AReaderInTheListenerCallsNothingOnceDestroyed) {
  // A writer keeps publishing while readers come and go: a handler that ran after its reader's
  // destructor returned would touch freed memory (ASan) or count a late call.
  uwb::dds::Participant p(options());
  uwb::dds::Writer<msg::RangeArrayPubSubType> w(p, uwb::dds::kRanges);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    msg::RangeArray a;
    for (uint32_t i = 1; !stop; ++i) {
      a.round(i);
      w.publish(a);
      std::this_thread::sleep_for(100us);
    }
  });
  std::atomic<int> late{0};
  uint64_t delivered = 0;
  for (int k = 0; k < 10; ++k) {
    auto alive = std::make_unique<std::atomic<bool>>(true);
    std::atomic<bool>* flag = alive.get();
    {
      uwb::dds::Reader<msg::RangeArrayPubSubType> r(
          p, uwb::dds::kRanges, [flag, &late](const msg::RangeArray&) { if (!flag->load()) ++late; },
          uwb::dds::Delivery::InListener);
      uwb::test::eventually([&] { return r.received() > 20; }, 2s);
      delivered += r.received();
    }
    alive->store(false);
    std::this_thread::sleep_for(5ms);
  }
  stop = true;
  writer.join();
  EXPECT_EQ(late.load(), 0);
  EXPECT_GT(delivered, 200u);
}

TEST(DdsLayer, DiagnosticsConvertBothWaysAndValuesAreFoundByKey) {
  uwb::dds::Diagnostic d;
  d.level = uwb::dds::Diagnostic::Error;
  d.name = "uwb_bridge: net0";
  d.message = "missing: /dev/ttyACM0";
  d.hardware_id = "/dev/ttyACM0";
  d.add("origin", "true");
  d.add("last_start", "request 7: held");
  const auto back = uwb::dds::from_diagnostic_array(uwb::dds::to_diagnostic_array({d, {}}, "net0"));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].level, d.level);
  EXPECT_EQ(back[0].name, d.name);
  EXPECT_EQ(back[0].message, d.message);
  EXPECT_EQ(back[0].hardware_id, d.hardware_id);
  EXPECT_EQ(back[0].values, d.values);
  EXPECT_EQ(back[0].value("last_start"), "request 7: held");
  EXPECT_EQ(back[0].value("connected", "true"), "true");
  EXPECT_TRUE(back[1].values.empty());
}

TEST(DdsLayer, UnknownParticipantProfileIsRefusedWithItsName) {
  uwb::dds::ParticipantOptions o = options();
  o.participant_profile = "no_such_profile";
  try {
    uwb::dds::Participant p(o);
    FAIL() << "created a participant from a missing profile";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_profile"), std::string::npos) << e.what();
  }
}

TEST(DdsLayer, UdpOnlyProfileDisablesSharedMemory) {
  uwb::dds::ParticipantOptions o = options();
  o.participant_profile = "udp_only";
  uwb::dds::Participant p(o);
  const auto qos = p.get()->get_qos();
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 1u);
}

}  // namespace
