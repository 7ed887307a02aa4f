#include "cyclone_participant.hpp"

#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace uwb::interop {
namespace {

std::runtime_error cyclone_error(const std::string& what, dds_return_t rc) {
  return std::runtime_error("Cyclone DDS: " + what + ": " + dds_strretcode(rc));
}

struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

QosPtr make_qos(RosQos preset) {
  QosPtr qos(dds_create_qos());
  switch (preset) {
    case RosQos::kDefault:
      dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 10);
      break;
    case RosQos::kSensorData:
      dds_qset_reliability(qos.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 5);
      break;
    case RosQos::kLatched:
      dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(qos.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
      break;
    case RosQos::kTfListener:
      dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 100);
      break;
  }
  return qos;
}

}  // namespace

std::string loopback_cyclone_config() {
  std::string tracing;
  // Set UWB_INTEROP_CYCLONE_TRACE=/path/file.log to see Cyclone's discovery when a test fails.
  if (const char* trace = std::getenv("UWB_INTEROP_CYCLONE_TRACE")) {
    tracing = std::string("<Tracing><Verbosity>finest</Verbosity><OutputFile>") + trace +
              "</OutputFile></Tracing>";
  }
  return "<CycloneDDS><Domain id=\"any\">"
         "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General>"
         // Fast DDS numbers its participants per process (the tenth one in a process listens on
         // the port of index 9), so the peer ports cover many indices, not Cyclone's default 9.
         "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>99</MaxAutoParticipantIndex>"
         "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>" +
         tracing + "</Domain></CycloneDDS>";
}

const char* to_string(RosQos qos) {
  switch (qos) {
    case RosQos::kDefault:
      return "ROS 2 default (reliable, volatile, keep last 10)";
    case RosQos::kSensorData:
      return "ROS 2 sensor data (best effort, volatile, keep last 5)";
    case RosQos::kLatched:
      return "latched (reliable, transient local, keep last 1)";
    case RosQos::kTfListener:
      return "tf2 listener (reliable, volatile, keep last 100)";
  }
  return "?";
}

CycloneParticipant::CycloneParticipant(uint32_t domain_id) {
  const std::string config = loopback_cyclone_config();
  domain_ = dds_create_domain(domain_id, config.c_str());
  if (domain_ < 0) throw cyclone_error("cannot create domain " + std::to_string(domain_id), domain_);
  participant_ = dds_create_participant(domain_id, nullptr, nullptr);
  if (participant_ < 0) {
    const dds_return_t rc = participant_;
    dds_delete(domain_);
    throw cyclone_error("cannot create a participant on domain " + std::to_string(domain_id), rc);
  }
  participants_reader_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
  if (participants_reader_ < 0) {
    const dds_return_t rc = participants_reader_;
    dds_delete(domain_);
    throw cyclone_error("cannot read the DCPSParticipant built-in topic", rc);
  }
}

int CycloneParticipant::discovered_participants() const {
  dds_guid_t self;
  if (const dds_return_t rc = dds_get_guid(participant_, &self); rc < 0) throw cyclone_error("guid", rc);
  constexpr int kMax = 64;
  void* samples[kMax] = {};
  dds_sample_info_t infos[kMax];
  const dds_return_t n = dds_read(participants_reader_, samples, infos, kMax, kMax);
  if (n < 0) throw cyclone_error("read DCPSParticipant", n);
  int remote = 0;
  for (int i = 0; i < n; ++i) {
    const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
    if (infos[i].valid_data && infos[i].instance_state == DDS_IST_ALIVE &&
        std::memcmp(&p->key, &self, sizeof self) != 0)
      ++remote;
  }
  dds_return_loan(participants_reader_, samples, n);
  return remote;
}

CycloneParticipant::~CycloneParticipant() {
  dds_delete(participant_);
  dds_delete(domain_);
}

dds_entity_t CycloneParticipant::topic(const dds_topic_descriptor_t& descriptor,
                                       const std::string& wire_name) {
  auto it = topics_.find(wire_name);
  if (it != topics_.end()) return it->second;
  const dds_entity_t t = dds_create_topic(participant_, &descriptor, wire_name.c_str(), nullptr, nullptr);
  if (t < 0)
    throw cyclone_error("cannot create topic " + wire_name + " of type " + descriptor.m_typename, t);
  topics_.emplace(wire_name, t);
  return t;
}

namespace detail {

dds_entity_t create_reader(CycloneParticipant& participant, dds_entity_t topic, RosQos qos) {
  const QosPtr q = make_qos(qos);
  const dds_entity_t reader = dds_create_reader(participant.get(), topic, q.get(), nullptr);
  if (reader < 0) throw cyclone_error(std::string("cannot create a reader, QoS ") + to_string(qos), reader);
  return reader;
}

dds_entity_t create_writer(CycloneParticipant& participant, dds_entity_t topic, RosQos qos) {
  const QosPtr q = make_qos(qos);
  const dds_entity_t writer = dds_create_writer(participant.get(), topic, q.get(), nullptr);
  if (writer < 0) throw cyclone_error(std::string("cannot create a writer, QoS ") + to_string(qos), writer);
  return writer;
}

uint32_t matched_writers(dds_entity_t reader) {
  dds_subscription_matched_status_t status{};
  const dds_return_t rc = dds_get_subscription_matched_status(reader, &status);
  if (rc < 0) throw cyclone_error("subscription matched status", rc);
  return status.current_count;
}

uint32_t matched_readers(dds_entity_t writer) {
  dds_publication_matched_status_t status{};
  const dds_return_t rc = dds_get_publication_matched_status(writer, &status);
  if (rc < 0) throw cyclone_error("publication matched status", rc);
  return status.current_count;
}

int take_one(dds_entity_t reader, void* sample) {
  void* buffers[1] = {sample};
  dds_sample_info_t info;
  const dds_return_t n = dds_take(reader, buffers, &info, 1, 1);
  if (n < 0) throw cyclone_error("take", n);
  return n == 1 && info.valid_data ? 1 : 0;
}

void write(dds_entity_t writer, const void* sample) {
  const dds_return_t rc = dds_write(writer, sample);
  if (rc < 0) throw cyclone_error("write", rc);
}

void delete_entity(dds_entity_t entity) { dds_delete(entity); }

}  // namespace detail
}  // namespace uwb::interop
