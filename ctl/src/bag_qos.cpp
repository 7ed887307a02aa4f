#include "bag_qos.hpp"

#include <algorithm>
#include <stdexcept>

#include <fastdds/dds/publisher/Publisher.hpp>

namespace uwb::ctl {
namespace {
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

bag::QosDuration to_bag(const Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return bag::QosDuration{};
  return bag::QosDuration{d.seconds, d.nanosec};
}

bool finite(const bag::QosDuration& d) { return !(d == bag::QosDuration{}) && d.sec < 0x7fffffff; }

Duration_t to_dds(const bag::QosDuration& d) {
  return Duration_t(static_cast<int32_t>(d.sec), static_cast<uint32_t>(d.nsec));
}

}  // namespace

bag::QosProfile to_bag_qos(const fdds::DataWriterQos& qos) {
  bag::QosProfile p;
  p.history = qos.history().kind == fdds::KEEP_ALL_HISTORY_QOS ? bag::History::KeepAll : bag::History::KeepLast;
  p.depth = qos.history().depth;
  p.reliability = qos.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS ? bag::Reliability::Reliable
                                                                           : bag::Reliability::BestEffort;
  p.durability = qos.durability().kind == fdds::VOLATILE_DURABILITY_QOS ? bag::Durability::Volatile
                                                                        : bag::Durability::TransientLocal;
  p.deadline = to_bag(qos.deadline().period);
  p.lifespan = to_bag(qos.lifespan().duration);
  p.liveliness = qos.liveliness().kind == fdds::AUTOMATIC_LIVELINESS_QOS       ? bag::Liveliness::Automatic
                 : qos.liveliness().kind == fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS ? bag::Liveliness::ManualByTopic
                                                                                 : bag::Liveliness::ManualByNode;
  p.liveliness_lease_duration = to_bag(qos.liveliness().lease_duration);
  return p;
}

void apply_bag_qos(const bag::QosProfile& p, fdds::DataWriterQos& qos) {
  if (p.reliability == bag::Reliability::Reliable) qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  if (p.reliability == bag::Reliability::BestEffort) qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  if (p.durability == bag::Durability::TransientLocal) qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  if (p.durability == bag::Durability::Volatile) qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  if (p.history == bag::History::KeepAll) qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  if (p.history == bag::History::KeepLast) {
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = static_cast<int32_t>(std::clamp<int64_t>(p.depth, 1, 10000));
    auto& limits = qos.resource_limits();
    if (limits.max_samples_per_instance > 0)
      limits.max_samples_per_instance = std::max(limits.max_samples_per_instance, qos.history().depth);
    if (limits.max_samples > 0) limits.max_samples = std::max(limits.max_samples, limits.max_samples_per_instance);
  }
  if (finite(p.deadline)) qos.deadline().period = to_dds(p.deadline);
  if (finite(p.lifespan)) qos.lifespan().duration = to_dds(p.lifespan);
  if (p.liveliness == bag::Liveliness::Automatic) qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  if (p.liveliness == bag::Liveliness::ManualByTopic) qos.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  if (finite(p.liveliness_lease_duration)) qos.liveliness().lease_duration = to_dds(p.liveliness_lease_duration);
}

fdds::DataWriterQos writer_qos_of_profile(dds::Participant& participant, const std::string& name) {
  fdds::Publisher* publisher = participant.get()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (publisher == nullptr) throw std::runtime_error("cannot create a publisher");
  fdds::DataWriterQos qos = publisher->get_default_datawriter_qos();
  const auto rc = publisher->get_datawriter_qos_from_profile(name, qos);
  participant.get()->delete_publisher(publisher);
  if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("no QoS profile '" + name + "' in the XML profiles");
  return qos;
}

}  // namespace uwb::ctl
