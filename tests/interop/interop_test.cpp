// Fast DDS (our uwb::dds writers and readers, with the project's QoS profiles) <-> Cyclone DDS 0.10
// (the DDS under rmw_cyclonedds_cpp), in one process over loopback UDP, for every message type:
// ROS 2 topic names (rt/...), ROS 2 type names (pkg::msg::dds_::T_), ROS 2 QoS on the Cyclone side,
// and every field of a sample with no field at its default compared after the trip.
#include <gtest/gtest.h>

#include <chrono>
#include <optional>
#include <string>

#include "cyclone_participant.hpp"
#include "fast_loopback_participant.hpp"
#include "flatten_cyclone.hpp"
#include "flatten_fast.hpp"
#include "inbox.hpp"
#include "interop_cases.hpp"
#include "message_samples.hpp"
#include "to_cyclone.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/writer.hpp"

namespace uwb::interop {
namespace {

using namespace std::chrono_literals;

constexpr std::chrono::milliseconds kMatchTimeout = 5s;
constexpr std::chrono::milliseconds kSampleTimeout = 3s;

template <typename... Cs>
struct CaseList {
  template <typename C>
  static constexpr int index = IndexOf<C, Cs...>::value;
  static constexpr int size = sizeof...(Cs);
};
using Cases = CaseList<Range, RangeArray, CalibrationCommand, CalibrationStatus, Anchor, AnchorMap,
                       TagFix, TagPose, Tf, AnchorMarkers>;

// Each test runs in a process of its own (gtest_discover_tests) beside others (ctest -j), so each
// gets a domain id of its own: 30 + 3 * case + test kind for the first eight cases (30..53), then
// 60 + 3 * (case - 8) + test kind, past the 54..59 of tests/support/domains.hpp (ros2_client_test),
// inside the 30..69 kept for interop.
enum TestKind { kFastToCyclone = 0, kCycloneToFast = 1, kLateJoiner = 2 };
constexpr int kFirstDomain = 30;
constexpr int kCasesBeforeGap = 8;
constexpr int kFirstDomainAfterGap = 60;
static_assert(kFirstDomain + 3 * kCasesBeforeGap - 1 < 54, "the first cases' domains must end before 54");
static_assert(kFirstDomainAfterGap + 3 * (Cases::size - kCasesBeforeGap) - 1 <= 69,
              "interop domain ids must stay in 30..69");
template <typename Case>
int domain_for(TestKind kind) {
  constexpr int index = Cases::index<Case>;
  return index < kCasesBeforeGap ? kFirstDomain + 3 * index + kind
                                 : kFirstDomainAfterGap + 3 * (index - kCasesBeforeGap) + kind;
}

template <typename T>
Leaves leaves_of(const T& message) {
  Leaves leaves;
  flatten(message, "", leaves);
  return leaves;
}

// Both participants know each other before any endpoint exists. Endpoints announced while the
// other side does not know the participant yet are dropped there and only come back with the next
// discovery heartbeat (1 s or 3 s later), which would make matching slow and its time erratic.
::testing::AssertionResult discovered_each_other(const FastLoopbackParticipant& fast,
                                                 const CycloneParticipant& cyclone, int domain) {
  if (wait_until(kMatchTimeout, [&] {
        return fast.discovered_participants() >= 1 && cyclone.discovered_participants() >= 1;
      }))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "domain " << domain << ", after " << kMatchTimeout.count() << " ms: our participant discovered "
         << fast.discovered_participants() << " others, the Cyclone participant "
         << cyclone.discovered_participants() << " (loopback only: " << loopback_cyclone_config() << ")";
}

// ROS 2's names on both stacks, before anything goes on the wire.
template <typename Case>
void expect_ros2_names(const std::string& wire_topic) {
  typename Case::PubSubType fast_type;
  EXPECT_STREQ(fast_type.getName(), Case::kWireType) << "fastddsgen's wire type name";
  EXPECT_STREQ(Case::descriptor().m_typename, Case::kWireType) << "idlc's wire type name";
  EXPECT_EQ(wire_topic, "rt" + Case::ros_topic());
}

// Our writer -> a ROS 2 default-QoS Cyclone reader and a best-effort (sensor data) one.
template <typename Case>
void fast_dds_writer_to_cyclone_readers() {
  using CSample = CycloneSample<typename Case::Cyclone>;
  const int domain = domain_for<Case>(kFastToCyclone);
  const std::string wire = dds::wire_topic_name(Case::ros_topic());
  expect_ros2_names<Case>(wire);

  FastLoopbackParticipant fast(domain);
  CycloneParticipant cyclone(static_cast<uint32_t>(domain));
  ASSERT_TRUE(discovered_each_other(fast, cyclone, domain));
  dds::Writer<typename Case::PubSubType> writer(fast.get(), Case::ros_topic(), Case::profile());
  CycloneReader<typename Case::Cyclone> reliable(cyclone, Case::descriptor(), wire, RosQos::kDefault);
  CycloneReader<typename Case::Cyclone> best_effort(cyclone, Case::descriptor(), wire, RosQos::kSensorData);
  ASSERT_TRUE(wait_until(kMatchTimeout, [&] {
    return writer.matched_readers() == 2 && reliable.matched_writers() == 1 &&
           best_effort.matched_writers() == 1;
  })) << "domain " << domain << ", " << wire << ", after " << kMatchTimeout.count()
      << " ms: our writer (profile " << Case::profile() << "_writer) matched "
      << writer.matched_readers() << " of 2 Cyclone readers; the " << to_string(RosQos::kDefault)
      << " reader matched " << reliable.matched_writers() << " writers, the "
      << to_string(RosQos::kSensorData) << " reader " << best_effort.matched_writers();

  const auto sent = make_sample<typename Case::Message>(1);
  const Leaves sent_leaves = leaves_of(sent);
  ASSERT_TRUE(no_default_leaf(sent_leaves));
  ASSERT_TRUE(writer.publish(sent));

  std::optional<CSample> got = reliable.take(kSampleTimeout);
  ASSERT_TRUE(got.has_value()) << "the " << to_string(RosQos::kDefault) << " Cyclone reader got nothing on "
                               << wire << " within " << kSampleTimeout.count() << " ms";
  EXPECT_TRUE(same_leaves(sent_leaves, leaves_of(got->get()))) << "at the " << to_string(RosQos::kDefault) << " reader";

  // Best effort may lose a datagram: the writer repeats the same sample until one arrives.
  std::optional<CSample> got_best_effort;
  const auto deadline = std::chrono::steady_clock::now() + kSampleTimeout;
  while (!got_best_effort && std::chrono::steady_clock::now() < deadline) {
    got_best_effort = best_effort.take(250ms);
    if (!got_best_effort) writer.publish(sent);
  }
  ASSERT_TRUE(got_best_effort.has_value()) << "the " << to_string(RosQos::kSensorData)
                                           << " Cyclone reader got nothing on " << wire;
  EXPECT_TRUE(same_leaves(sent_leaves, leaves_of(got_best_effort->get())))
      << "at the " << to_string(RosQos::kSensorData) << " reader";
}

// A Cyclone writer with a ROS 2 node's QoS -> our reader.
template <typename Case>
void cyclone_writer_to_fast_dds_reader() {
  using Message = typename Case::Message;
  const int domain = domain_for<Case>(kCycloneToFast);
  const std::string wire = dds::wire_topic_name(Case::ros_topic());
  expect_ros2_names<Case>(wire);
  // Our reader of a transient-local topic is transient local, and DDS matches it only with a
  // transient-local writer: a ROS 2 node publishes such a topic with the latched QoS.
  const RosQos qos = Case::kTransientLocal ? RosQos::kLatched : RosQos::kDefault;

  FastLoopbackParticipant fast(domain);
  CycloneParticipant cyclone(static_cast<uint32_t>(domain));
  ASSERT_TRUE(discovered_each_other(fast, cyclone, domain));
  Inbox<Message> inbox;
  dds::Reader<typename Case::PubSubType> reader(fast.get(), Case::ros_topic(), Case::profile(),
                                                [&](const Message& m) { inbox.push(m); });
  CycloneWriter<typename Case::Cyclone> writer(cyclone, Case::descriptor(), wire, qos);
  ASSERT_TRUE(wait_until(kMatchTimeout, [&] {
    return writer.matched_readers() == 1 && reader.matched_writers() == 1;
  })) << "domain " << domain << ", " << wire << ", after " << kMatchTimeout.count()
      << " ms: the " << to_string(qos) << " Cyclone writer matched " << writer.matched_readers()
      << " readers, our reader (profile " << Case::profile() << "_reader) matched "
      << reader.matched_writers() << " writers";

  const auto original = make_sample<Message>(2);
  ASSERT_TRUE(no_default_leaf(leaves_of(original)));
  CycloneSample<typename Case::Cyclone> sent(Case::descriptor());
  to_cyclone(original, sent.get());
  const Leaves sent_leaves = leaves_of(sent.get());
  ASSERT_TRUE(same_leaves(leaves_of(original), sent_leaves)) << "to_cyclone() dropped a field";
  writer.write(sent);

  const std::optional<Message> got = inbox.pop(kSampleTimeout);
  ASSERT_TRUE(got.has_value()) << "our reader got nothing on " << wire << " within "
                               << kSampleTimeout.count() << " ms";
  EXPECT_TRUE(same_leaves(sent_leaves, leaves_of(*got)));
  EXPECT_TRUE(*got == original) << "fastddsgen's operator== sees a difference";
}

// `ros2 topic echo --qos-durability transient_local`, or a nav2-style latched subscription, started
// after the map or status was published, still gets the newest one.
template <typename Case>
void late_joining_latched_cyclone_reader() {
  static_assert(Case::kTransientLocal, "only transient-local topics keep samples for late joiners");
  using Message = typename Case::Message;
  const int domain = domain_for<Case>(kLateJoiner);
  const std::string wire = dds::wire_topic_name(Case::ros_topic());

  FastLoopbackParticipant fast(domain);
  dds::Writer<typename Case::PubSubType> writer(fast.get(), Case::ros_topic(), Case::profile());
  const auto older = make_sample<Message>(3);
  const auto newest = make_sample<Message>(4);
  ASSERT_TRUE(writer.publish(older));
  ASSERT_TRUE(writer.publish(newest));

  CycloneParticipant cyclone(static_cast<uint32_t>(domain));
  ASSERT_TRUE(discovered_each_other(fast, cyclone, domain));
  CycloneReader<typename Case::Cyclone> latched(cyclone, Case::descriptor(), wire, RosQos::kLatched);
  // Takes about 3 s, like `ros2 topic echo` would: our writer's first heartbeat to the new reader
  // reaches Cyclone before Cyclone has processed the writer's SEDP announcement, so Cyclone asks
  // for the sample only at the writer's next periodic heartbeat (Fast DDS's default period, 3 s).
  auto got = latched.take(kMatchTimeout + kSampleTimeout);
  ASSERT_TRUE(got.has_value()) << "domain " << domain << ", " << wire << ": the late-joining "
                               << to_string(RosQos::kLatched) << " Cyclone reader (matched "
                               << latched.matched_writers() << " writers) got nothing";
  EXPECT_TRUE(same_leaves(leaves_of(newest), leaves_of(got->get())));
}

#define UWB_INTEROP_TESTS(CASE)                                                                  \
  TEST(Interop##CASE, FastDdsWriterToRos2DefaultAndBestEffortCycloneReaders) {                  \
    fast_dds_writer_to_cyclone_readers<CASE>();                                                 \
  }                                                                                             \
  TEST(Interop##CASE, Ros2CycloneWriterToFastDdsReader) { cyclone_writer_to_fast_dds_reader<CASE>(); }
#define UWB_INTEROP_LATCHED_TEST(CASE)                                                           \
  TEST(Interop##CASE, LateJoiningLatchedCycloneReaderGetsTheNewestSample) {                     \
    late_joining_latched_cyclone_reader<CASE>();                                                \
  }

UWB_INTEROP_TESTS(Range)
UWB_INTEROP_TESTS(RangeArray)
UWB_INTEROP_TESTS(CalibrationCommand)
UWB_INTEROP_TESTS(CalibrationStatus)
UWB_INTEROP_LATCHED_TEST(CalibrationStatus)
UWB_INTEROP_TESTS(Anchor)
UWB_INTEROP_LATCHED_TEST(Anchor)
UWB_INTEROP_TESTS(AnchorMap)
UWB_INTEROP_LATCHED_TEST(AnchorMap)
UWB_INTEROP_TESTS(TagFix)
UWB_INTEROP_TESTS(TagPose)
UWB_INTEROP_TESTS(Tf)
UWB_INTEROP_TESTS(AnchorMarkers)
UWB_INTEROP_LATCHED_TEST(AnchorMarkers)

}  // namespace
}  // namespace uwb::interop
