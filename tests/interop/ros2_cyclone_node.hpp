// A ROS 2 node on Cyclone DDS, the way rmw_cyclonedds_cpp builds one, for the tests against the
// real uwb_calibrator and uwb_localizer processes: samples copied from our fastddsgen messages,
// bounded waits for the sample a test is after, and the QoS-incompatibility statuses that tell why
// a ROS 2 endpoint does not match one of ours.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "cyclone_participant.hpp"
#include "cyclone_sample.hpp"
#include "to_cyclone.hpp"

namespace uwb::interop {

// A Cyclone sample holding a copy of the fastddsgen `message` (see to_cyclone()).
template <typename C, typename Fast>
CycloneSample<C> cyclone_copy(const Fast& message, const dds_topic_descriptor_t& descriptor) {
  CycloneSample<C> sample(descriptor);
  to_cyclone(message, sample.get());
  return sample;
}

// Takes samples from `reader` until one satisfies `wanted` (the others are dropped), waiting at most
// `timeout` in all; nullopt when none did.
template <typename T, typename Predicate>
std::optional<CycloneSample<T>> take_until(CycloneReader<T>& reader, std::chrono::milliseconds timeout,
                                           Predicate wanted) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    std::optional<CycloneSample<T>> sample = reader.take(left);
    if (!sample) return std::nullopt;
    if (wanted(sample->get())) return sample;
  }
}

// A Cyclone reader or writer created with one of ROS 2's QoS presets and nothing else: only its
// statuses are looked at (matching, incompatible QoS). Deleted with the object.
class CycloneEndpoint {
 public:
  enum class Kind { kReader, kWriter };
  CycloneEndpoint(CycloneParticipant& participant, const dds_topic_descriptor_t& descriptor,
                  const std::string& wire_topic, Kind kind, RosQos qos);
  ~CycloneEndpoint();
  CycloneEndpoint(const CycloneEndpoint&) = delete;
  CycloneEndpoint& operator=(const CycloneEndpoint&) = delete;

  Kind kind() const { return kind_; }
  // Remote endpoints matched now.
  uint32_t matched() const;
  // Remote endpoints found incompatible so far, and the QoS policy of the last one
  // (DDS_INVALID_QOS_POLICY_ID while there was none).
  uint32_t incompatible_count() const;
  uint32_t last_incompatible_policy() const;

 private:
  Kind kind_;
  dds_entity_t entity_;
};

// "RELIABILITY", "DURABILITY", ... for a dds_qos_policy_id_t; "NONE" for DDS_INVALID_QOS_POLICY_ID.
std::string qos_policy_name(uint32_t policy_id);

}  // namespace uwb::interop
