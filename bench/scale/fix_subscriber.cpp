#include "fix_subscriber.hpp"

#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "uwb/dds/topics.hpp"

namespace uwb::bench {

namespace fdds = eprosima::fastdds::dds;

FixSubscriber::FixSubscriber(dds::Participant& participant, int depth, Handler handler)
    : participant_(participant), handler_(std::move(handler)) {
  topic_ = participant.topic(dds::wire_topic_name(dds::kTags.ros_name),
                             fdds::TypeSupport(new uwb_msgs::msg::TagFixPubSubType()));
  subscriber_ = participant.get()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber_ == nullptr) throw std::runtime_error("cannot create a subscriber for /uwb/tags");
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  qos.resource_limits().max_samples = depth;
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = depth;
  qos.resource_limits().allocated_samples = depth / 4;
  reader_ = subscriber_->create_datareader(topic_.get(), qos, this, fdds::StatusMask::data_available());
  if (reader_ == nullptr) {
    participant.get()->delete_subscriber(subscriber_);
    throw std::runtime_error("cannot create the /uwb/tags reader");
  }
}

FixSubscriber::~FixSubscriber() {
  reader_->set_listener(nullptr);
  subscriber_->delete_datareader(reader_);
  participant_.get()->delete_subscriber(subscriber_);
}

void FixSubscriber::on_data_available(fdds::DataReader* reader) {
  uwb_msgs::msg::TagFix fix;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&fix, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    if (info.valid_data) handler_(fix);
}

}  // namespace uwb::bench
