#include "fast_loopback_participant.hpp"

#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

namespace uwb::interop {

FastLoopbackParticipant::FastLoopbackParticipant(int domain_id) {
  namespace fdds = eprosima::fastdds::dds;
  dds::load_profiles("");  // the project's built-in profiles, as every participant of ours
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name("uwb_interop_test");
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {"127.0.0.1"};
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports = {
      std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(), udp};
  // Only participant discovery is listened to; entity statuses stay with the entities.
  participant_ = factory->create_participant(domain_id, qos, this, fdds::StatusMask::none());
  if (participant_ == nullptr)
    throw std::runtime_error("Fast DDS: cannot create a loopback participant on domain " +
                             std::to_string(domain_id));
  attached_ = std::make_unique<dds::Participant>(participant_);
}

void FastLoopbackParticipant::on_participant_discovery(
    eprosima::fastdds::dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  if (info.status == Status::DISCOVERED_PARTICIPANT) ++discovered_;
  if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) --discovered_;
}

FastLoopbackParticipant::~FastLoopbackParticipant() {
  participant_->set_listener(nullptr);
  attached_.reset();
  participant_->delete_contained_entities();
  eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace uwb::interop
