#include "uwb/dds/presence.hpp"

#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>

#include <diagnostic_msgs/msg/DiagnosticStatusPubSubTypes.h>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <spdlog/spdlog.h>

#include "uwb/dds/writer.hpp"

namespace uwb::dds {

namespace fdds = eprosima::fastdds::dds;
using Status = diagnostic_msgs::msg::DiagnosticStatus;
using StatusType = diagnostic_msgs::msg::DiagnosticStatusPubSubType;

namespace {

Status announcement(const std::string& group, int member, int members) {
  Status s;
  s.level(0);
  s.name("uwb_localizer shard");
  s.message("shard " + std::to_string(member) + " of " + std::to_string(members));
  s.hardware_id(group);
  diagnostic_msgs::msg::KeyValue k;
  k.key("shard");
  k.value(std::to_string(member));
  s.values().push_back(k);
  k.key("shards");
  k.value(std::to_string(members));
  s.values().push_back(k);
  return s;
}

// The member number a sample announces for `group`; -1 when it is another group's or malformed.
int announced_member(const Status& s, const std::string& group) {
  if (s.hardware_id() != group) return -1;
  for (const auto& kv : s.values()) {
    if (kv.key() != "shard") continue;
    char* end = nullptr;
    const long m = std::strtol(kv.value().c_str(), &end, 10);
    if (end != kv.value().c_str() && *end == '\0' && m >= 0 && m < kMaxShards) return static_cast<int>(m);
  }
  return -1;
}

}  // namespace

class Presence::Impl : private fdds::DataReaderListener {
 public:
  Impl(Participant& participant, const TopicSpec& spec, const std::string& group, int member, int members,
       Clock::duration lease, std::function<void()> on_heard)
      : participant_(participant), group_(group), member_(member), lease_(lease), on_heard_(std::move(on_heard)),
        announcement_(announcement(group, member, members)), writer_(participant, spec) {
    topic_ = participant.topic(wire_topic_name(spec.ros_name), fdds::TypeSupport(new StatusType()));
    subscriber_ = participant.get()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (subscriber_ == nullptr) throw std::runtime_error(std::string("cannot create a subscriber for ") + spec.ros_name);
    reader_ = subscriber_->create_datareader_with_profile(topic_.get(), std::string(spec.profile) + "_reader", this,
                                                          fdds::StatusMask::data_available());
    if (reader_ == nullptr) {
      participant.get()->delete_subscriber(subscriber_);
      throw std::runtime_error(std::string("cannot create the reader of ") + spec.ros_name + " from QoS profile '" +
                               spec.profile + "_reader'");
    }
  }
  ~Impl() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
    participant_.get()->delete_subscriber(subscriber_);
  }

  void announce(const Values& values) {
    Status s = announcement_;
    for (const auto& [key, value] : values) {
      diagnostic_msgs::msg::KeyValue kv;
      kv.key(key);
      kv.value(value);
      s.values().push_back(kv);
    }
    if (!writer_.publish(s)) spdlog::warn("could not say on /uwb/localizer/shards: {}", announcement_.message());
  }

  std::map<int, Values> others_heard(Clock::time_point now) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::map<int, Values> out;
    for (const auto& [member, heard] : last_heard_)
      if (now - heard < lease_) out[member] = values_.at(member);
    return out;
  }

  ShardMask others_alive(Clock::time_point now) const {
    std::lock_guard<std::mutex> lock(mutex_);
    ShardMask m = 0;
    for (const auto& [member, heard] : last_heard_)
      if (now - heard < lease_) m |= ShardMask{1} << member;
    return m;
  }

 private:
  void on_data_available(fdds::DataReader* reader) override {
    Status s;
    fdds::SampleInfo info;
    bool heard = false;
    while (reader->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const int m = announced_member(s, group_);
      if (m < 0 || m == member_) continue;  // another deployment's, or our own announcement
      Values values;
      for (const auto& kv : s.values())
        if (kv.key() != "shard" && kv.key() != "shards") values.emplace_back(kv.key(), kv.value());
      std::lock_guard<std::mutex> lock(mutex_);
      last_heard_[m] = Clock::now();
      values_[m] = std::move(values);
      heard = true;
    }
    if (heard && on_heard_) on_heard_();
  }

  Participant& participant_;
  const std::string group_;
  const int member_;
  const Clock::duration lease_;
  const std::function<void()> on_heard_;
  const Status announcement_;
  mutable std::mutex mutex_;
  std::map<int, Clock::time_point> last_heard_;  // member -> its last announcement here
  std::map<int, Values> values_;                 // member -> the values of that announcement
  Writer<StatusType> writer_;
  std::shared_ptr<fdds::Topic> topic_;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

Presence::Presence(Participant& participant, const TopicSpec& topic, const std::string& group, int member,
                   int members, Clock::duration lease, std::function<void()> on_heard)
    : impl_(std::make_unique<Impl>(participant, topic, group, member, members, lease, std::move(on_heard))) {}
Presence::~Presence() = default;
void Presence::announce(const Values& values) { impl_->announce(values); }
ShardMask Presence::others_alive(Clock::time_point now) const { return impl_->others_alive(now); }
std::map<int, Presence::Values> Presence::others_heard(Clock::time_point now) const {
  return impl_->others_heard(now);
}

}  // namespace uwb::dds
