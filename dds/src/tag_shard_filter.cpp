#include "uwb/dds/tag_shard_filter.hpp"

#include <cstdlib>
#include <mutex>
#include <string>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>

namespace uwb::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::vector<std::string> tag_shard_filter_parameters(int shard, ShardMask alive) {
  return {std::to_string(shard), mask_parameter(alive)};
}

bool serves_any_tag(const uint8_t* cdr, std::size_t size, int shard, ShardMask alive) {
  if (cdr == nullptr || size < 4) return false;
  // FastBuffer only reads through this pointer (Cdr's deserialisation never writes).
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<uint8_t*>(cdr)), size);
  eprosima::fastcdr::Cdr in(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    in.read_encapsulation();
    int32_t sec;
    uint32_t nanosec, round, count;
    std::string frame_id;
    in >> sec >> nanosec >> frame_id >> round >> count;  // std_msgs/Header, round, ranges' length
    for (uint32_t i = 0; i < count; ++i) {
      uint16_t initiator, responder, samples;
      uint8_t kind, quality;
      float distance, stddev;
      in >> sec >> nanosec >> initiator >> responder >> kind >> distance >> stddev >> samples >> quality;
      if (kind == 1 /* KIND_ANCHOR_TAG */ && shard_of(initiator, alive) == shard) return true;
    }
  } catch (...) {
    return false;  // cut short (NotEnoughMemoryException), a bad encapsulation (BadParamException)
  }
  return false;
}

namespace {

// Fast DDS's two interfaces have no virtual destructor: our objects are only ever deleted as
// themselves (delete_content_filter casts back), never through the interface.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"

// One shard reader's filter; the factory updates its parameters when the shard's view changes.
class TagShardFilter final : public fdds::IContentFilter {
 public:
  void set(int shard, ShardMask alive) {
    std::lock_guard<std::mutex> lock(mutex_);
    shard_ = shard;
    alive_ = alive;
  }
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    int shard;
    ShardMask alive;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      shard = shard_;
      alive = alive_;
    }
    return serves_any_tag(payload.data, payload.length, shard, alive);
  }

 private:
  mutable std::mutex mutex_;  // evaluate() runs on writer threads, set() on discovery's
  int shard_ = -1;
  ShardMask alive_ = 0;
};

class TagShardFilterFactory final : public fdds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char*, const char*, const fdds::TopicDataType*,
                                     const char* expression, const ParameterSeq& parameters,
                                     fdds::IContentFilter*& instance) override {
    if (expression != nullptr && std::string(expression) != kTagShardExpression)
      return ReturnCode_t::RETCODE_BAD_PARAMETER;
    if (parameters.length() != 2 || parameters[0] == nullptr || parameters[1] == nullptr)
      return ReturnCode_t::RETCODE_BAD_PARAMETER;
    char* end = nullptr;
    const long shard = std::strtol(parameters[0], &end, 10);
    const auto alive = parse_mask_parameter(parameters[1]);
    if (end == parameters[0] || *end != '\0' || shard < 0 || shard >= kMaxShards || !alive)
      return ReturnCode_t::RETCODE_BAD_PARAMETER;
    auto* filter = instance == nullptr ? new TagShardFilter() : static_cast<TagShardFilter*>(instance);
    filter->set(static_cast<int>(shard), *alive);
    instance = filter;
    return ReturnCode_t::RETCODE_OK;
  }
  ReturnCode_t delete_content_filter(const char*, fdds::IContentFilter* instance) override {
    delete static_cast<TagShardFilter*>(instance);
    return ReturnCode_t::RETCODE_OK;
  }
};

#pragma GCC diagnostic pop

}  // namespace

void register_tag_shard_filter(fdds::DomainParticipant* participant) {
  // Never destroyed: Fast DDS keeps the pointer as long as the participant lives, which may be
  // past the end of main() for an application's own participant.
  static auto* const factory = new TagShardFilterFactory();
  if (participant->lookup_content_filter_factory(kTagShardFilterClass) == nullptr)
    participant->register_content_filter_factory(kTagShardFilterClass, factory);
}

}  // namespace uwb::dds
