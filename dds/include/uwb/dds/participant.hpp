// RAII ownership of a Fast DDS DomainParticipant, shared by every node of a process.
//
// A Participant either creates its DomainParticipant (standalone executables) or attaches to one
// the application owns (embedding: the application keeps ownership; we only create and delete our
// own entities on it). Topics are shared between the nodes on one Participant and deleted when the
// last user lets go.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "uwb/config/security.hpp"

namespace uwb::dds {

struct ParticipantOptions {
  int domain_id = 0;
  std::string name = "uwb";          // participant name, seen by discovery tools
  std::string profiles_file;         // XML profiles to load; empty = the project's built-in profiles
  std::string participant_profile;   // empty = UWB_PARTICIPANT_PROFILE, else the default profile
  std::optional<config::SecurityFiles> security;  // DDS Security with these files; nullopt = off
};

// Loads the XML profiles once per process: FASTRTPS_DEFAULT_PROFILES_FILE (Fast DDS's own variable)
// first, then `profiles_file` or the built-in profiles. Throws std::runtime_error on a broken file.
void load_profiles(const std::string& profiles_file);

class Participant {
 public:
  // Creates and owns a DomainParticipant. Throws std::runtime_error with the reason on failure.
  explicit Participant(const ParticipantOptions& options);
  // Attaches to an application's participant; never deletes it.
  explicit Participant(eprosima::fastdds::dds::DomainParticipant* external);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  int domain_id() const;

  // Registers `type` (once per name) and returns the shared topic for `wire_name`. When the
  // application already has a topic of that name and type on an attached participant (rt/tf of its
  // own tf2 broadcaster, say), that one is used and left to the application.
  std::shared_ptr<eprosima::fastdds::dds::Topic> topic(const std::string& wire_name,
                                                       eprosima::fastdds::dds::TypeSupport type);

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::unique_ptr<eprosima::fastdds::dds::DomainParticipantListener> listener_;  // owned participants only
  bool owned_ = false;
  std::mutex mutex_;
  std::map<std::string, std::weak_ptr<eprosima::fastdds::dds::Topic>> topics_;
};

}  // namespace uwb::dds

namespace uwb::config {
struct Deployment;
}

namespace uwb::dds {
// Domain (ROS_DOMAIN_ID overrides), profiles file and participant profile of a deployment.
// Throws config::ConfigError on a bad ROS_DOMAIN_ID.
ParticipantOptions participant_options(const config::Deployment& deployment, const std::string& name);
}  // namespace uwb::dds
