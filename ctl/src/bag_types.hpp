// The message types uwb_ctl records and plays, by ROS 2 type name: the contract's uwb_msgs types.
// Each knows how to record a topic as CDR bytes, check that bytes are one of its messages, and
// publish bytes again.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "uwb/dds/participant.hpp"
#include "uwb/dds/topics.hpp"
#include "uwb/dds/writer.hpp"

namespace uwb::ctl {

using CdrHandler = std::function<void(std::vector<uint8_t>)>;

// A writer that takes a message as CDR bytes.
class CdrPublisher {
 public:
  virtual ~CdrPublisher() = default;
  // False when the bytes are not one message of the type, or DDS refused the sample.
  virtual bool publish(const std::vector<uint8_t>& cdr) = 0;
  virtual int matched_readers() const = 0;
  // Until every reader acknowledged what was written (reliable writers), at most `timeout`.
  virtual bool wait_for_acknowledgments(std::chrono::milliseconds timeout) = 0;
};

struct MessageType {
  const char* ros_type;  // "uwb_msgs/msg/RangeArray"
  // A reader of `spec` (its reader profile) that hands over every sample as CDR.
  std::shared_ptr<void> (*record)(dds::Participant& participant, const dds::TopicSpec& spec, CdrHandler handler);
  // True when `cdr` is one whole message of the type.
  bool (*valid)(const std::vector<uint8_t>& cdr);
  // A writer of `ros_name` from `profile` ("" = Fast DDS's defaults) with `adjust` applied.
  std::unique_ptr<CdrPublisher> (*publisher)(dds::Participant& participant, const std::string& ros_name,
                                             const std::string& profile,
                                             const std::function<void(eprosima::fastdds::dds::DataWriterQos&)>& adjust);
};

// nullptr when uwb_ctl does not know the type.
const MessageType* find_message_type(const std::string& ros_type);
// "uwb_msgs/msg/RangeArray, ..." for error messages.
std::string message_type_names();

}  // namespace uwb::ctl
