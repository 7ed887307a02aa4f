#include "bag_types.hpp"

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "uwb/dds/cdr.hpp"
#include "uwb/dds/reader.hpp"

namespace uwb::ctl {
namespace {
namespace msg = uwb_msgs::msg;

template <typename PubSubType>
class TypedPublisher : public CdrPublisher {
 public:
  TypedPublisher(dds::Participant& participant, const std::string& ros_name, const std::string& profile,
                 const typename dds::Writer<PubSubType>::QosAdjustment& adjust)
      : writer_(participant, ros_name, profile, adjust) {}

  bool publish(const std::vector<uint8_t>& cdr) override {
    return dds::from_cdr<PubSubType>(cdr, message_) && writer_.publish(message_);
  }
  int matched_readers() const override { return writer_.matched_readers(); }
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) override {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    const eprosima::fastrtps::Duration_t d(static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000));
    return writer_.raw()->wait_for_acknowledgments(d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

 private:
  dds::Writer<PubSubType> writer_;
  typename PubSubType::type message_;
};

template <typename PubSubType>
struct Kit {
  static std::shared_ptr<void> record(dds::Participant& participant, const dds::TopicSpec& spec, CdrHandler handler) {
    return std::make_shared<dds::Reader<PubSubType>>(participant, spec, [handler](const typename PubSubType::type& m) {
      std::vector<uint8_t> cdr;
      try {
        cdr = dds::to_cdr<PubSubType>(m);
      } catch (const std::exception&) {
        // An empty sample tells the handler that this one could not be serialized.
      }
      handler(std::move(cdr));
    });
  }
  static bool valid(const std::vector<uint8_t>& cdr) {
    typename PubSubType::type m;
    return dds::from_cdr<PubSubType>(cdr, m);
  }
  static std::unique_ptr<CdrPublisher> publisher(
      dds::Participant& participant, const std::string& ros_name, const std::string& profile,
      const std::function<void(eprosima::fastdds::dds::DataWriterQos&)>& adjust) {
    return std::make_unique<TypedPublisher<PubSubType>>(participant, ros_name, profile, adjust);
  }
};

template <typename PubSubType>
constexpr MessageType type_of(const char* ros_type) {
  return MessageType{ros_type, &Kit<PubSubType>::record, &Kit<PubSubType>::valid, &Kit<PubSubType>::publisher};
}

const MessageType kTypes[] = {
    type_of<msg::RangeArrayPubSubType>("uwb_msgs/msg/RangeArray"),
    type_of<msg::CalibrationCommandPubSubType>("uwb_msgs/msg/CalibrationCommand"),
    type_of<msg::CalibrationStatusPubSubType>("uwb_msgs/msg/CalibrationStatus"),
    type_of<msg::AnchorMapPubSubType>("uwb_msgs/msg/AnchorMap"),
    type_of<msg::TagFixPubSubType>("uwb_msgs/msg/TagFix"),
};

}  // namespace

const MessageType* find_message_type(const std::string& ros_type) {
  for (const MessageType& t : kTypes)
    if (ros_type == t.ros_type) return &t;
  return nullptr;
}

std::string message_type_names() {
  std::string names;
  for (const MessageType& t : kTypes) names += (names.empty() ? "" : ", ") + std::string(t.ros_type);
  return names;
}

}  // namespace uwb::ctl
