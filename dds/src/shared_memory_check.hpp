// The container /dev/shm trap, detected. Fast DDS 2.9 talks to a participant it believes is on
// this host (same host name and IPv4 addresses) through its shared-memory locators only, endpoint
// discovery included. Processes that share the network but each have their own /dev/shm
// (`docker run --net=host` without `--ipc=host`, or `unshare --ipc --mount`) therefore discover
// each other's participants over UDP and then never match a reader or writer: nothing flows, and
// Fast DDS logs nothing. (Each private /dev/shm often hands out the same port numbers, so the
// peer's port segment may well exist here: it is our own.)
//
// The same silence follows a restart after kill -9 on one host: the new process opens the dead
// one's port number anew, and peers that wrote to the old port keep writing to the old segment.
// Both are why our default participant profile has no shared memory (qos/uwb_profiles.xml); they
// remain for the shared_memory profile and an operator's profiles.
//
// This listener warns, once per peer, naming the fix (participant_profile: udp_only), when a
// participant that Fast DDS will reach over shared memory
//  - announces a shared-memory port that our /dev/shm does not have (certain), or
//  - has shown none of its readers or writers `grace` after its discovery (endpoint discovery
//    takes milliseconds over shared memory; ours always have endpoints).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>
#include <fastdds/rtps/common/RemoteLocators.hpp>

namespace uwb::dds {

// The ports of the shared-memory unicast locators in `locators` (others are ignored).
std::vector<uint32_t> shared_memory_ports(const eprosima::fastrtps::rtps::RemoteLocatorList& locators);
// Those of `ports` for which `shm_dir` holds no Fast DDS port segment (fastrtps_port<port>).
std::vector<uint32_t> missing_shared_memory_ports(const std::vector<uint32_t>& ports, const std::string& shm_dir);

// The warning for participant `remote`; `missing` = its ports absent here (may be empty: then
// the reason is that no endpoint of it showed up within `grace`).
std::string shared_memory_trap_message(const std::string& remote, const std::vector<uint32_t>& missing,
                                       std::chrono::milliseconds grace, const std::string& shm_dir);

class SharedMemoryCheck : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit SharedMemoryCheck(std::chrono::milliseconds grace = std::chrono::seconds(4),
                             std::string shm_dir = "/dev/shm");
  ~SharedMemoryCheck() override;
  SharedMemoryCheck(const SharedMemoryCheck&) = delete;
  SharedMemoryCheck& operator=(const SharedMemoryCheck&) = delete;

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

  // Warnings logged so far; peers discovered that Fast DDS reaches over shared memory.
  int warnings() const;
  int peers_over_shared_memory() const;

 private:
  struct Peer {
    std::string name;
    std::chrono::steady_clock::time_point discovered;
    bool shared_memory = false;  // discovered, and reached over shared memory
    bool has_endpoints = false;
    bool warned = false;
  };
  void endpoint_seen(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix);
  void watch();
  void warn(Peer& peer, const std::vector<uint32_t>& missing);

  const std::chrono::milliseconds grace_;
  const std::string shm_dir_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<eprosima::fastrtps::rtps::GuidPrefix_t, Peer> peers_;
  int warnings_ = 0;
  bool stopping_ = false;
  std::thread watcher_;
};

}  // namespace uwb::dds
