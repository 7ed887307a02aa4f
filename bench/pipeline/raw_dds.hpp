// Plain Fast DDS, no uwb::dds::Reader in the way: a DataReader whose listener takes each sample
// on Fast DDS's own receive thread and hands it to a callback at once (the echo writes it back from
// there). With the project's participant and topic profiles, so only our Reader/handler layer
// differs from the uwb::dds path.
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

#include "uwb/dds/participant.hpp"
#include "uwb/dds/topics.hpp"

namespace uwb::bench {

class RawRangeWriter {
 public:
  RawRangeWriter(dds::Participant& participant, const std::string& ros_name);
  ~RawRangeWriter();
  RawRangeWriter(const RawRangeWriter&) = delete;
  RawRangeWriter& operator=(const RawRangeWriter&) = delete;
  bool write(const uwb_msgs::msg::RangeArray& sample);
  int matched_readers() const;

 private:
  dds::Participant& participant_;
  std::shared_ptr<eprosima::fastdds::dds::Topic> topic_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

// `callback` runs on Fast DDS's receive thread, inside on_data_available; `profile` names the
// XML reader profile without "_reader" ("ranges", "tags").
template <typename PubSubType>
class RawReader : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Message = typename PubSubType::type;
  using Callback = std::function<void(const Message&)>;
  RawReader(dds::Participant& participant, const std::string& ros_name, const std::string& profile, Callback callback)
      : participant_(participant), callback_(std::move(callback)) {
    namespace fdds = eprosima::fastdds::dds;
    topic_ = participant.topic(dds::wire_topic_name(ros_name), fdds::TypeSupport(new PubSubType()));
    subscriber_ = participant.get()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (subscriber_ == nullptr) throw std::runtime_error("cannot create a subscriber for " + ros_name);
    reader_ = subscriber_->create_datareader_with_profile(topic_.get(), profile + "_reader", this,
                                                          fdds::StatusMask::data_available());
    if (reader_ == nullptr) throw std::runtime_error("cannot create the reader of " + ros_name);
  }
  ~RawReader() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
    participant_.get()->delete_subscriber(subscriber_);
  }
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;

  int matched_writers() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      if (info.valid_data) callback_(sample_);
  }

  dds::Participant& participant_;
  Callback callback_;
  Message sample_;
  std::shared_ptr<eprosima::fastdds::dds::Topic> topic_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace uwb::bench
