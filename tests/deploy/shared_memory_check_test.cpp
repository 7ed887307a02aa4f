// The /dev/shm trap detector (dds/src/shared_memory_check): the port lookup, and in one process
// (one /dev/shm, shared memory reachable): a peer with readers or writers is never reported, a
// peer that shows none within the grace period is, and peers of the default or the udp_only
// profile (UDPv4 only) are not watched at all.
// The real trap (private /dev/shm per process) is tests/deploy/shm_trap_test.sh.
#include <fstream>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/common/Locator.h>
#include <gtest/gtest.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

#include "domains.hpp"
#include "process.hpp"
#include "shared_memory_check.hpp"
#include "uwb/dds/participant.hpp"
#include "uwb/dds/writer.hpp"

namespace {
using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using uwb::dds::SharedMemoryCheck;
using uwb::test::eventually;

TEST(SharedMemoryCheck, FindsTheAnnouncedPortsMissingFromTheDirectory) {
  uwb::test::TempDir dir("shmcheck");
  std::ofstream(dir.file("fastrtps_port7411")) << "";
  rtps::RemoteLocatorList locators(4, 4);
  rtps::Locator_t shm1(LOCATOR_KIND_SHM, 7411), shm2(LOCATOR_KIND_SHM, 7413), udp(LOCATOR_KIND_UDPv4, 7415);
  locators.add_unicast_locator(shm1);
  locators.add_unicast_locator(udp);
  locators.add_unicast_locator(shm2);
  const auto ports = uwb::dds::shared_memory_ports(locators);
  EXPECT_EQ(ports, (std::vector<uint32_t>{7411, 7413}));
  EXPECT_EQ(uwb::dds::missing_shared_memory_ports(ports, dir.path()), (std::vector<uint32_t>{7413}));
  const std::string m = uwb::dds::shared_memory_trap_message("uwb_calibrator", {7413}, 4000ms, "/dev/shm");
  EXPECT_NE(m.find("'uwb_calibrator'"), std::string::npos) << m;
  EXPECT_NE(m.find("7413"), std::string::npos) << m;
  EXPECT_NE(m.find("participant_profile: udp_only"), std::string::npos) << m;
  const std::string late = uwb::dds::shared_memory_trap_message("x", {}, 4000ms, "/dev/shm");
  EXPECT_NE(late.find("within 4 s"), std::string::npos) << late;
}

// A participant of ours with its own SharedMemoryCheck (short grace), the way Participant has one.
struct Watched {
  explicit Watched(int domain, std::chrono::milliseconds grace) : check(grace) {
    uwb::dds::load_profiles("");
    auto* f = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos = f->get_default_participant_qos();
    qos.name("watcher");
    participant = f->create_participant(domain, qos, &check, fdds::StatusMask::none());
  }
  ~Watched() {
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
  SharedMemoryCheck check;
  fdds::DomainParticipant* participant = nullptr;
};

uwb::dds::ParticipantOptions options(int domain, const std::string& profile = "") {
  uwb::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "peer";
  o.participant_profile = profile;
  return o;
}

TEST(SharedMemoryCheck, APeerWithEndpointsIsNotReported) {
  const int domain = uwb::test::domain::kDeployShmCheck;
  Watched w(domain, 300ms);
  ASSERT_NE(w.participant, nullptr);
  uwb::dds::Participant peer(options(domain, "shared_memory"));
  uwb::dds::Writer<uwb_msgs::msg::RangeArrayPubSubType> writer(peer, uwb::dds::kRanges);
  ASSERT_TRUE(eventually([&] { return w.check.peers_over_shared_memory() == 1; }, 10s));
  std::this_thread::sleep_for(1s);  // > 3 x the grace
  EXPECT_EQ(w.check.warnings(), 0);
}

TEST(SharedMemoryCheck, APeerWithoutEndpointsIsReportedOnce) {
  const int domain = uwb::test::domain::kDeployShmCheck + 1;
  Watched w(domain, 300ms);
  ASSERT_NE(w.participant, nullptr);
  // No reader, no writer: as seen across private /dev/shm.
  uwb::dds::Participant peer(options(domain, "shared_memory"));
  ASSERT_TRUE(eventually([&] { return w.check.warnings() == 1; }, 10s));
  std::this_thread::sleep_for(600ms);
  EXPECT_EQ(w.check.warnings(), 1);
}

TEST(SharedMemoryCheck, DefaultAndUdpOnlyPeersAreNotWatched) {
  const int domain = uwb::test::domain::kDeployShmCheck + 2;
  Watched w(domain, 300ms);
  ASSERT_NE(w.participant, nullptr);
  // Neither announces a shared-memory locator: no profile named is UDPv4 only, like udp_only.
  uwb::dds::Participant by_default(options(domain));
  uwb::dds::Participant udp_only(options(domain, "udp_only"));
  std::this_thread::sleep_for(1500ms);
  EXPECT_EQ(w.check.peers_over_shared_memory(), 0);
  EXPECT_EQ(w.check.warnings(), 0);
}

}  // namespace
