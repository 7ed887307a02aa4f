// The Cyclone DDS side of the interop test: a participant confined to the loopback interface, and
// readers and writers with ROS 2's QoS presets, as a rmw_cyclonedds_cpp node would create them.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>

#include "cyclone_sample.hpp"

namespace uwb::interop {

// The Cyclone configuration used: loopback only, no multicast, unicast discovery of the
// participant ports 0..99 of 127.0.0.1.
std::string loopback_cyclone_config();

// ROS 2 (rclcpp) QoS presets.
enum class RosQos {
  kDefault,     // rclcpp::QoS(10): reliable, volatile, keep last 10
  kSensorData,  // rclcpp::SensorDataQoS(): best effort, volatile, keep last 5
  kLatched,     // what nav2 uses for maps: reliable, transient local, keep last 1
  kTfListener,  // tf2_ros::TransformListener on /tf: reliable, volatile, keep last 100
};
const char* to_string(RosQos qos);

// A Cyclone DomainParticipant on `domain_id`, configured by loopback_cyclone_config().
// Throws std::runtime_error with Cyclone's reason on failure.
class CycloneParticipant {
 public:
  explicit CycloneParticipant(uint32_t domain_id);
  ~CycloneParticipant();
  CycloneParticipant(const CycloneParticipant&) = delete;
  CycloneParticipant& operator=(const CycloneParticipant&) = delete;

  dds_entity_t get() const { return participant_; }
  // Remote participants this one has discovered and that are alive.
  int discovered_participants() const;
  // The topic `wire_name` of `descriptor`'s type, created once per name.
  dds_entity_t topic(const dds_topic_descriptor_t& descriptor, const std::string& wire_name);

 private:
  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
  dds_entity_t participants_reader_ = 0;  // DCPSParticipant, the built-in topic
  std::map<std::string, dds_entity_t> topics_;
};

namespace detail {
dds_entity_t create_reader(CycloneParticipant& participant, dds_entity_t topic, RosQos qos);
dds_entity_t create_writer(CycloneParticipant& participant, dds_entity_t topic, RosQos qos);
uint32_t matched_writers(dds_entity_t reader);
uint32_t matched_readers(dds_entity_t writer);
// Takes one sample into `sample` (a zeroed C struct; the caller frees what Cyclone allocated in
// it). 1: valid data, 0: nothing or only an instance-state change; throws on a Cyclone error.
int take_one(dds_entity_t reader, void* sample);
void write(dds_entity_t writer, const void* sample);
void delete_entity(dds_entity_t entity);
}  // namespace detail

template <typename T>
class CycloneReader {
 public:
  CycloneReader(CycloneParticipant& participant, const dds_topic_descriptor_t& descriptor,
                const std::string& wire_topic, RosQos qos)
      : descriptor_(descriptor),
        reader_(detail::create_reader(participant, participant.topic(descriptor, wire_topic), qos)) {}
  ~CycloneReader() { detail::delete_entity(reader_); }
  CycloneReader(const CycloneReader&) = delete;
  CycloneReader& operator=(const CycloneReader&) = delete;

  uint32_t matched_writers() const { return detail::matched_writers(reader_); }

  // The next sample with valid data, waiting at most `timeout`; nullopt when none came.
  std::optional<CycloneSample<T>> take(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      CycloneSample<T> sample(descriptor_);
      if (detail::take_one(reader_, &sample.get()) == 1) return sample;
      if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      dds_sleepfor(DDS_MSECS(5));
    }
  }

 private:
  const dds_topic_descriptor_t& descriptor_;
  dds_entity_t reader_;
};

template <typename T>
class CycloneWriter {
 public:
  CycloneWriter(CycloneParticipant& participant, const dds_topic_descriptor_t& descriptor,
                const std::string& wire_topic, RosQos qos)
      : writer_(detail::create_writer(participant, participant.topic(descriptor, wire_topic), qos)) {}
  ~CycloneWriter() { detail::delete_entity(writer_); }
  CycloneWriter(const CycloneWriter&) = delete;
  CycloneWriter& operator=(const CycloneWriter&) = delete;

  uint32_t matched_readers() const { return detail::matched_readers(writer_); }
  void write(const CycloneSample<T>& sample) { detail::write(writer_, &sample.get()); }

 private:
  dds_entity_t writer_;
};

}  // namespace uwb::interop
