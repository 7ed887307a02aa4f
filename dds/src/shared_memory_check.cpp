#include "shared_memory_check.hpp"

#include <sys/stat.h>

#include <sstream>

#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <spdlog/spdlog.h>

namespace uwb::dds {
namespace rtps = eprosima::fastrtps::rtps;

std::vector<uint32_t> shared_memory_ports(const rtps::RemoteLocatorList& locators) {
  std::vector<uint32_t> ports;
  for (const rtps::Locator_t& l : locators.unicast)
    if (l.kind == LOCATOR_KIND_SHM) ports.push_back(l.port);
  return ports;
}

std::vector<uint32_t> missing_shared_memory_ports(const std::vector<uint32_t>& ports, const std::string& shm_dir) {
  std::vector<uint32_t> missing;
  for (uint32_t port : ports) {
    // Fast DDS 2.9's SharedMemGlobal names a port's segment <domain>_port<port>, domain "fastrtps".
    const std::string segment = shm_dir + "/fastrtps_port" + std::to_string(port);
    struct stat st {};
    if (::stat(segment.c_str(), &st) != 0) missing.push_back(port);
  }
  return missing;
}

std::string shared_memory_trap_message(const std::string& remote, const std::vector<uint32_t>& missing,
                                       std::chrono::milliseconds grace, const std::string& shm_dir) {
  std::ostringstream m;
  m << "participant '" << remote << "' runs on this host as far as Fast DDS can tell (it talks to it over shared "
       "memory only), but ";
  if (!missing.empty()) {
    m << "the shared-memory port" << (missing.size() > 1 ? "s" : "");
    for (size_t i = 0; i < missing.size(); ++i) m << (i == 0 ? " " : ", ") << missing[i];
    m << " it announces " << (missing.size() > 1 ? "are" : "is") << " not in " << shm_dir << " here";
  } else {
    m << "none of its readers or writers was discovered within " << grace.count() / 1000.0 << " s";
  }
  m << ": the processes probably do not share " << shm_dir
    << " (containers on one network without --ipc=host?), or one of the two replaces a process killed "
       "with kill -9 whose shared-memory port the other still writes to (Fast DDS 2.9), and then nothing will "
       "match or flow. Set `participant_profile: udp_only` in the deployment file (or "
       "UWB_PARTICIPANT_PROFILE=udp_only; no profile named is UDPv4 only too) for every participant, or share "
    << shm_dir << " between them and restart every participant.";
  return m.str();
}

SharedMemoryCheck::SharedMemoryCheck(std::chrono::milliseconds grace, std::string shm_dir)
    : grace_(grace), shm_dir_(std::move(shm_dir)), watcher_([this] { watch(); }) {}

SharedMemoryCheck::~SharedMemoryCheck() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  watcher_.join();
}

int SharedMemoryCheck::warnings() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return warnings_;
}

int SharedMemoryCheck::peers_over_shared_memory() const {
  std::lock_guard<std::mutex> lock(mutex_);
  int n = 0;
  for (const auto& [prefix, peer] : peers_) n += peer.shared_memory ? 1 : 0;
  return n;
}

void SharedMemoryCheck::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                                 rtps::ParticipantDiscoveryInfo&& info) {
  const rtps::GuidPrefix_t& prefix = info.info.m_guid.guidPrefix;
  std::lock_guard<std::mutex> lock(mutex_);
  if (info.status == rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
      info.status == rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
    peers_.erase(prefix);
    return;
  }
  if (info.status != rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
  // Fast DDS has already dropped the shared-memory locators it will not use (another host, or no
  // shared-memory transport of ours): a peer with some left is one it reaches over shared memory.
  const std::vector<uint32_t> ports = shared_memory_ports(info.info.metatraffic_locators);
  if (ports.empty()) return;
  Peer& peer = peers_[prefix];
  peer.shared_memory = true;
  peer.name = info.info.m_participantName.to_string();
  peer.discovered = std::chrono::steady_clock::now();
  const std::vector<uint32_t> missing = missing_shared_memory_ports(ports, shm_dir_);
  if (!missing.empty()) warn(peer, missing);
}

void SharedMemoryCheck::on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                                rtps::ReaderDiscoveryInfo&& info) {
  endpoint_seen(info.info.guid().guidPrefix);
}

void SharedMemoryCheck::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                               rtps::WriterDiscoveryInfo&& info) {
  endpoint_seen(info.info.guid().guidPrefix);
}

void SharedMemoryCheck::endpoint_seen(const rtps::GuidPrefix_t& prefix) {
  // Kept even before (or without) the participant's own discovery callback: endpoint discovery
  // may overtake it.
  std::lock_guard<std::mutex> lock(mutex_);
  peers_[prefix].has_endpoints = true;
}

void SharedMemoryCheck::watch() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, std::chrono::milliseconds(250));
    const auto now = std::chrono::steady_clock::now();
    for (auto& [prefix, peer] : peers_)
      if (peer.shared_memory && !peer.warned && !peer.has_endpoints && now - peer.discovered >= grace_)
        warn(peer, {});
  }
}

// Called with mutex_ held.
void SharedMemoryCheck::warn(Peer& peer, const std::vector<uint32_t>& missing) {
  if (peer.warned) return;
  peer.warned = true;
  ++warnings_;
  spdlog::warn("{}", shared_memory_trap_message(peer.name, missing, grace_, shm_dir_));
}

}  // namespace uwb::dds
