// Our Fast DDS participant confined to loopback, the way rmw_fastrtps_cpp does it for
// ROS_LOCALHOST_ONLY=1: shared memory plus UDPv4 on 127.0.0.1 only.
//
// Needed because the Cyclone side is confined to loopback (brief), and a Fast DDS participant with
// the default transports advertises only its non-loopback addresses when the host has any (here
// 192.0.2.2 on eth0); a loopback-only Cyclone participant cannot reach those and drops the
// participant ("no unicast address" in its discovery trace). Everything else is ours: the
// DomainParticipant starts from the project's default participant QoS, and uwb::dds::Participant
// attaches to it the way an application that owns its participant does (docs/interfaces.md, Library).
#pragma once

#include <atomic>
#include <memory>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "uwb/dds/participant.hpp"

namespace uwb::interop {

class FastLoopbackParticipant : private eprosima::fastdds::dds::DomainParticipantListener {
 public:
  // Throws std::runtime_error when Fast DDS cannot create the participant.
  explicit FastLoopbackParticipant(int domain_id);
  ~FastLoopbackParticipant() override;
  FastLoopbackParticipant(const FastLoopbackParticipant&) = delete;
  FastLoopbackParticipant& operator=(const FastLoopbackParticipant&) = delete;

  dds::Participant& get() { return *attached_; }
  // Remote participants discovered and not gone since.
  int discovered_participants() const { return discovered_.load(); }

 private:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;

  std::atomic<int> discovered_{0};
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::unique_ptr<dds::Participant> attached_;
};

}  // namespace uwb::interop
