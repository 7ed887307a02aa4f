#include "ros2_cyclone_node.hpp"

#include <stdexcept>

namespace uwb::interop {
namespace {

std::runtime_error cyclone_error(const std::string& what, dds_return_t rc) {
  return std::runtime_error("Cyclone DDS: " + what + ": " + dds_strretcode(rc));
}

}  // namespace

CycloneEndpoint::CycloneEndpoint(CycloneParticipant& participant, const dds_topic_descriptor_t& descriptor,
                                 const std::string& wire_topic, Kind kind, RosQos qos)
    : kind_(kind) {
  const dds_entity_t topic = participant.topic(descriptor, wire_topic);
  entity_ = kind == Kind::kReader ? detail::create_reader(participant, topic, qos)
                                  : detail::create_writer(participant, topic, qos);
}

CycloneEndpoint::~CycloneEndpoint() { detail::delete_entity(entity_); }

uint32_t CycloneEndpoint::matched() const {
  return kind_ == Kind::kReader ? detail::matched_writers(entity_) : detail::matched_readers(entity_);
}

uint32_t CycloneEndpoint::incompatible_count() const {
  if (kind_ == Kind::kReader) {
    dds_requested_incompatible_qos_status_t status{};
    if (const dds_return_t rc = dds_get_requested_incompatible_qos_status(entity_, &status); rc < 0)
      throw cyclone_error("requested incompatible QoS status", rc);
    return status.total_count;
  }
  dds_offered_incompatible_qos_status_t status{};
  if (const dds_return_t rc = dds_get_offered_incompatible_qos_status(entity_, &status); rc < 0)
    throw cyclone_error("offered incompatible QoS status", rc);
  return status.total_count;
}

uint32_t CycloneEndpoint::last_incompatible_policy() const {
  // Reading a status resets only its *_change field, never total_count or last_policy_id.
  if (kind_ == Kind::kReader) {
    dds_requested_incompatible_qos_status_t status{};
    if (const dds_return_t rc = dds_get_requested_incompatible_qos_status(entity_, &status); rc < 0)
      throw cyclone_error("requested incompatible QoS status", rc);
    return status.last_policy_id;
  }
  dds_offered_incompatible_qos_status_t status{};
  if (const dds_return_t rc = dds_get_offered_incompatible_qos_status(entity_, &status); rc < 0)
    throw cyclone_error("offered incompatible QoS status", rc);
  return status.last_policy_id;
}

std::string qos_policy_name(uint32_t policy_id) {
  switch (policy_id) {
    case DDS_INVALID_QOS_POLICY_ID:
      return "NONE";
    case DDS_DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY";
    case DDS_HISTORY_QOS_POLICY_ID:
      return "HISTORY";
    case DDS_DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case DDS_LIVELINESS_QOS_POLICY_ID:
      return "LIVELINESS";
    case DDS_OWNERSHIP_QOS_POLICY_ID:
      return "OWNERSHIP";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID:
      return "DESTINATION_ORDER";
    case DDS_PRESENTATION_QOS_POLICY_ID:
      return "PRESENTATION";
    case DDS_PARTITION_QOS_POLICY_ID:
      return "PARTITION";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    default:
      return "policy " + std::to_string(policy_id);
  }
}

}  // namespace uwb::interop
