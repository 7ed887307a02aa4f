// The benchmark's /uwb/tags reader: RELIABLE and VOLATILE like the contract's profile, but with a
// deep history (a consumer of 10 000 fixes/s on a shared machine stalls longer than the profile's
// 100 samples last: 10 ms), and taking samples in the listener itself.
#pragma once

#include <functional>
#include <memory>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <uwb_msgs/msg/TagFixPubSubTypes.h>

#include "uwb/dds/participant.hpp"

namespace uwb::bench {

class FixSubscriber : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Handler = std::function<void(const uwb_msgs::msg::TagFix&)>;
  FixSubscriber(dds::Participant& participant, int depth, Handler handler);
  ~FixSubscriber() override;
  FixSubscriber(const FixSubscriber&) = delete;
  FixSubscriber& operator=(const FixSubscriber&) = delete;

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

  dds::Participant& participant_;
  Handler handler_;
  std::shared_ptr<eprosima::fastdds::dds::Topic> topic_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace uwb::bench
