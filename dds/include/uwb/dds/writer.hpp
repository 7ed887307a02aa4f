// A typed DataWriter on its own Publisher, created from the XML profile "<profile>_writer".
// It counts its matched readers as discovery reports them, so that a writer of a volatile topic
// can leave out what no reader would get (publish_if_read).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>

#include "uwb/dds/participant.hpp"
#include "uwb/dds/topics.hpp"

namespace uwb::dds {

template <typename PubSubType>
class Writer : private eprosima::fastdds::dds::DataWriterListener {
 public:
  using Message = typename PubSubType::type;

  using QosAdjustment = std::function<void(eprosima::fastdds::dds::DataWriterQos&)>;

  // From the profile "<profile>_writer". With `adjust`, the profile's QoS (the default QoS when
  // `profile` is empty) is changed by it first: uwb_ctl play gives writers a bag's recorded QoS.
  Writer(Participant& participant, const std::string& ros_name, const std::string& profile,
         const QosAdjustment& adjust = {})
      : participant_(participant) {
    namespace fdds = eprosima::fastdds::dds;
    topic_ = participant.topic(wire_topic_name(ros_name), fdds::TypeSupport(new PubSubType()));
    publisher_ = participant.get()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (publisher_ == nullptr) throw std::runtime_error("cannot create a publisher for " + ros_name);
    if (adjust) {
      fdds::DataWriterQos qos = publisher_->get_default_datawriter_qos();
      if (!profile.empty() && publisher_->get_datawriter_qos_from_profile(profile + "_writer", qos) !=
                                  eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        participant.get()->delete_publisher(publisher_);
        throw std::runtime_error("no QoS profile '" + profile + "_writer' for " + ros_name);
      }
      adjust(qos);
      writer_ = publisher_->create_datawriter(topic_.get(), qos, this, kMatched);
    } else {
      writer_ = publisher_->create_datawriter_with_profile(topic_.get(), profile + "_writer", this, kMatched);
    }
    if (writer_ == nullptr) {
      participant.get()->delete_publisher(publisher_);
      throw std::runtime_error("cannot create the writer of " + ros_name + " from QoS profile '" +
                               profile + "_writer' (is it in the XML profiles, is the QoS consistent?)");
    }
  }
  Writer(Participant& participant, const TopicSpec& spec)
      : Writer(participant, spec.ros_name, spec.profile) {}

  ~Writer() override {
    writer_->set_listener(nullptr);
    publisher_->delete_datawriter(writer_);
    participant_.get()->delete_publisher(publisher_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // False when the sample could not be queued (e.g. history full of unacknowledged samples past
  // the reliability's max_blocking_time).
  bool publish(const Message& msg) { return writer_->write(const_cast<Message*>(&msg)); }
  // For volatile topics only: writes when a reader is matched, else leaves the sample out and
  // returns true (no reader would ever get it: volatile keeps nothing for late joiners). Saves
  // the serialisation and the history of every sample nobody listens to (a pose per tag per fix).
  bool publish_if_read(const Message& msg) { return matched_.load(std::memory_order_relaxed) <= 0 || publish(msg); }

  // A reader is matched now (as the last discovery event said).
  bool has_readers() const { return matched_.load(std::memory_order_relaxed) > 0; }
  int matched_readers() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  eprosima::fastdds::dds::DataWriter* raw() const { return writer_; }

 private:
  static inline const eprosima::fastdds::dds::StatusMask kMatched =
      eprosima::fastdds::dds::StatusMask::publication_matched();
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    matched_.store(status.current_count, std::memory_order_relaxed);
  }

  Participant& participant_;
  std::shared_ptr<eprosima::fastdds::dds::Topic> topic_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::atomic<int> matched_{0};
};

}  // namespace uwb::dds
