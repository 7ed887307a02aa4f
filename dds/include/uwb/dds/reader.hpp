// A typed DataReader on its own Subscriber, created from the XML profile "<profile>_reader".
//
// Two ways to deliver a sample (Delivery), chosen per reader by what its handler does:
// - Worker (the default): the DDS listener thread only wakes a worker thread of the reader's own;
//   the worker takes the samples and calls the handler, so a handler may block (solve a round,
//   write to a device, wait on a lock held for long) without stalling Fast DDS. Samples wait in
//   the reader's history (the profile's depth) meanwhile. Costs a thread wake-up per burst.
// - InListener: Fast DDS's receive thread takes the samples and calls the handler itself, each
//   deserialised into one reused message (no second queue, no hand-off). For handlers that never
//   block: while one runs, nothing else arrives on that transport. A writer in the same process
//   delivers on its own thread (Fast DDS's intra-process delivery): its write() returns after the
//   handler did.
// Either way the handler is never called twice at once, and not after the destructor began.
//
// With a ContentFilter the reader subscribes a ContentFilteredTopic of its topic: writers that know
// the filter's class leave out what it refuses (uwb/dds/tag_shard_filter.hpp).
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>

#include "uwb/dds/participant.hpp"
#include "uwb/dds/topics.hpp"

namespace uwb::dds {

struct ContentFilter {
  std::string class_name;  // a factory registered on the participant
  std::string expression;
  std::vector<std::string> parameters;
};

enum class Delivery {
  Worker,      // on a thread of the reader's own: the handler may block
  InListener,  // on Fast DDS's receive thread: the handler must not block
};

template <typename PubSubType>
class Reader : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Message = typename PubSubType::type;
  using Handler = std::function<void(const Message&)>;

  Reader(Participant& participant, const std::string& ros_name, const std::string& profile, Handler handler,
         Delivery delivery = Delivery::Worker, const std::optional<ContentFilter>& filter = std::nullopt)
      : participant_(participant), handler_(std::move(handler)), delivery_(delivery) {
    namespace fdds = eprosima::fastdds::dds;
    topic_ = participant.topic(wire_topic_name(ros_name), fdds::TypeSupport(new PubSubType()));
    fdds::TopicDescription* subscribed = topic_.get();
    if (filter) subscribed = filtered_ = create_filtered(ros_name, *filter);
    subscriber_ = participant.get()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (subscriber_ == nullptr) {
      delete_filtered();
      throw std::runtime_error("cannot create a subscriber for " + ros_name);
    }
    // Samples may arrive (transient local) before the worker runs: it looks once at start. Set
    // before the reader exists, since from then on the listener thread writes it (under mutex_).
    pending_ = true;
    reader_ = subscriber_->create_datareader_with_profile(subscribed, profile + "_reader", this,
                                                          fdds::StatusMask::data_available());
    if (reader_ == nullptr) {
      participant.get()->delete_subscriber(subscriber_);
      delete_filtered();
      throw std::runtime_error("cannot create the reader of " + ros_name + " from QoS profile '" +
                               profile + "_reader' (is it in the XML profiles?)");
    }
    if (delivery_ == Delivery::Worker) worker_ = std::thread([this] { run(); });
  }
  Reader(Participant& participant, const TopicSpec& spec, Handler handler, Delivery delivery = Delivery::Worker,
         const std::optional<ContentFilter>& filter = std::nullopt)
      : Reader(participant, spec.ros_name, spec.profile, std::move(handler), delivery, filter) {}

  ~Reader() override {
    reader_->set_listener(nullptr);
    stop_worker();  // InListener: waits for a handler in progress (mutex_), and no other starts
    subscriber_->delete_datareader(reader_);
    participant_.get()->delete_subscriber(subscriber_);
    delete_filtered();
  }

  // A filtered reader's new parameters (discovery tells the writers). False when the filter
  // refuses them, or the reader has no filter.
  bool set_filter_parameters(const std::vector<std::string>& parameters) {
    return filtered_ != nullptr && filtered_->set_expression_parameters(parameters) == ReturnCode_t::RETCODE_OK;
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  int matched_writers() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }
  // Samples handed to the handler so far.
  uint64_t received() const { return received_.load(); }

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    if (delivery_ == Delivery::InListener) {
      // reader, not reader_: this may run before the constructor has stored reader_.
      std::lock_guard<std::mutex> lock(mutex_);
      if (!stopping_) take_all(reader, listener_msg_);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = true;
    }
    wake_.notify_one();
  }

  void take_all(eprosima::fastdds::dds::DataReader* reader, Message& msg) {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++received_;
      handler_(msg);
    }
  }

  void run() {
    Message msg;
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      wake_.wait(lock, [this] { return pending_ || stopping_; });
      if (stopping_) return;
      pending_ = false;
      lock.unlock();
      take_all(reader_, msg);
      lock.lock();
    }
  }

  void stop_worker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_one();
    if (worker_.joinable()) worker_.join();
  }

  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

  eprosima::fastdds::dds::ContentFilteredTopic* create_filtered(const std::string& ros_name, const ContentFilter& f) {
    // A name of its own per reader: a participant may hold several filtered readers of one topic.
    static std::atomic<unsigned> count{0};
    const std::string name = wire_topic_name(ros_name) + "/filtered_" + std::to_string(++count);
    auto* filtered = participant_.get()->create_contentfilteredtopic(name, topic_.get(), f.expression, f.parameters,
                                                                    f.class_name.c_str());
    if (filtered == nullptr)
      throw std::runtime_error("cannot create the content filter '" + f.class_name + "' of " + ros_name);
    return filtered;
  }
  void delete_filtered() {
    if (filtered_ != nullptr) participant_.get()->delete_contentfilteredtopic(filtered_);
    filtered_ = nullptr;
  }

  Participant& participant_;
  Handler handler_;
  const Delivery delivery_;
  Message listener_msg_;  // InListener: every sample is taken into this one (its buffers reused)
  std::shared_ptr<eprosima::fastdds::dds::Topic> topic_;
  eprosima::fastdds::dds::ContentFilteredTopic* filtered_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::thread worker_;
  std::mutex mutex_;  // Worker: guards pending_ and stopping_; InListener: held while handling
  std::condition_variable wake_;
  bool pending_ = false;
  bool stopping_ = false;
  std::atomic<uint64_t> received_{0};
};

}  // namespace uwb::dds
