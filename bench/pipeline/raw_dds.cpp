#include "raw_dds.hpp"

#include <stdexcept>

#include "uwb/dds/topics.hpp"

namespace uwb::bench {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

RawRangeWriter::RawRangeWriter(dds::Participant& participant, const std::string& ros_name) : participant_(participant) {
  topic_ = participant.topic(dds::wire_topic_name(ros_name), fdds::TypeSupport(new uwb_msgs::msg::RangeArrayPubSubType()));
  publisher_ = participant.get()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (publisher_ == nullptr) throw std::runtime_error("cannot create a publisher for " + ros_name);
  writer_ = publisher_->create_datawriter_with_profile(topic_.get(), "ranges_writer");
  if (writer_ == nullptr) throw std::runtime_error("cannot create the writer of " + ros_name);
}

RawRangeWriter::~RawRangeWriter() {
  publisher_->delete_datawriter(writer_);
  participant_.get()->delete_publisher(publisher_);
}

bool RawRangeWriter::write(const uwb_msgs::msg::RangeArray& sample) {
  return writer_->write(const_cast<uwb_msgs::msg::RangeArray*>(&sample));
}

int RawRangeWriter::matched_readers() const {
  fdds::PublicationMatchedStatus status;
  writer_->get_publication_matched_status(status);
  return status.current_count;
}

}  // namespace uwb::bench
