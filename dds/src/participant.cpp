#include "uwb/dds/participant.hpp"

#include <cstdlib>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "builtin_profiles.hpp"
#include "shared_memory_check.hpp"
#include "uwb/dds/security.hpp"
#include "uwb/dds/tag_shard_filter.hpp"

namespace uwb::dds {
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

void load_profiles(const std::string& profiles_file) {
  static std::mutex once_mutex;
  static bool loaded = false;
  std::lock_guard<std::mutex> lock(once_mutex);
  if (loaded) return;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // FASTRTPS_DEFAULT_PROFILES_FILE / DEFAULT_FASTRTPS_PROFILES.xml: loaded first, so an operator's
  // profiles of the same names win.
  factory->load_profiles();
  if (!profiles_file.empty()) {
    if (factory->load_XML_profiles_file(profiles_file) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error(profiles_file + ": Fast DDS could not load these XML profiles");
  } else {
    const std::string& xml = builtin_profiles_xml();
    if (factory->load_XML_profiles_string(xml.c_str(), xml.size()) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("the built-in QoS profiles failed to load (a build problem)");
  }
  loaded = true;
}

Participant::Participant(const ParticipantOptions& options) : owned_(true) {
  load_profiles(options.profiles_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  std::string profile = options.participant_profile;
  if (profile.empty()) {
    if (const char* env = std::getenv("UWB_PARTICIPANT_PROFILE")) profile = env;
  }
  if (profile.empty()) {
    // ROS 2's switch for nodes that talk over loopback only.
    if (const char* local = std::getenv("ROS_LOCALHOST_ONLY"); local != nullptr && std::string(local) == "1")
      profile = "localhost_only";
  }
  // No profile named: the default participant profile of FASTRTPS_DEFAULT_PROFILES_FILE when it
  // has one (the factory's default then differs from Fast DDS's own), else ours, uwb_participant:
  // UDPv4 only, not Fast DDS's shared memory + UDPv4 (why: qos/uwb_profiles.xml).
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  const bool defaulted = profile.empty() && qos == fdds::PARTICIPANT_QOS_DEFAULT;
  if (defaulted) profile = "uwb_participant";
  if (!profile.empty() && factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("no participant profile '" + profile + "'" + (defaulted ? " (the default)" : "") +
                             " in the loaded XML profiles" +
                             (options.profiles_file.empty() ? std::string() : " (" + options.profiles_file + ")"));
  qos.name(options.name);
  if (options.security) {
    for (auto& [name, value] : security_properties(*options.security))
      qos.properties().properties().emplace_back(name, value);
  }
  // Warns about participants whose shared memory we cannot reach (the container /dev/shm trap).
  // Not with DDS Security: there a peer without endpoints is one still authenticating, or one
  // refused (unauthenticated), and the warning would point at /dev/shm wrongly.
  if (!options.security) listener_ = std::make_unique<SharedMemoryCheck>();
  participant_ = factory->create_participant(options.domain_id, qos, listener_.get(), fdds::StatusMask::none());
  if (participant_ == nullptr)
    throw std::runtime_error("cannot create a DDS participant on domain " +
                             std::to_string(options.domain_id) +
                             (profile.empty() ? std::string() : " with profile '" + profile + "'") +
                             (options.security ? " with DDS Security (check that certificate, key and "
                                                 "permissions belong together and are signed by the CAs)"
                                               : std::string()));
  register_tag_shard_filter(participant_);
}

Participant::Participant(fdds::DomainParticipant* external) : participant_(external), owned_(false) {
  if (participant_ == nullptr) throw std::invalid_argument("Participant: null DomainParticipant");
  load_profiles("");
  register_tag_shard_filter(participant_);
}

Participant::~Participant() {
  if (owned_ && participant_ != nullptr) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

int Participant::domain_id() const { return participant_->get_domain_id(); }

std::shared_ptr<fdds::Topic> Participant::topic(const std::string& wire_name, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto existing = topics_[wire_name].lock()) return existing;
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot register type " + type_name);
  }
  fdds::Topic* raw = participant_->create_topic(wire_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (raw == nullptr) {
    // The application's own topic of this name and type: shared, never deleted here.
    auto* theirs = dynamic_cast<fdds::Topic*>(participant_->lookup_topicdescription(wire_name));
    if (theirs != nullptr && theirs->get_type_name() == type_name) {
      std::shared_ptr<fdds::Topic> shared(theirs, [](fdds::Topic*) {});
      topics_[wire_name] = shared;
      return shared;
    }
    throw std::runtime_error("cannot create topic " + wire_name + " of type " + type_name +
                             " (another part of the application may own it with another type)");
  }
  fdds::DomainParticipant* p = participant_;
  std::shared_ptr<fdds::Topic> topic(raw, [p](fdds::Topic* t) { p->delete_topic(t); });
  topics_[wire_name] = topic;
  return topic;
}

}  // namespace uwb::dds
