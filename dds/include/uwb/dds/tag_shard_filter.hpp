// The content filter of a localizer shard's /uwb/ranges reader (localizer.shards > 1).
//
// A shard's reader asks for the RangeArrays that hold a range of a tag it serves
// (uwb/dds/tag_shards.hpp). Every uwb participant registers the filter's factory, so the writers
// of /uwb/ranges (the bridges, uwb_ctl play) evaluate it for each shard reader and send a shard
// only its share: its CPU scales with its share, not with the whole network. A writer without the
// factory (a stock ROS 2 node) sends everything, and the shard's reader filters on arrival.
//
// The expression is kTagShardExpression; the parameters are the shard's index (decimal) and the
// shards alive (mask_parameter). A shard that sees another die or come back changes them, and
// discovery carries the change to the writers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "uwb/dds/tag_shards.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace uwb::dds {

inline constexpr const char* kTagShardFilterClass = "UWB_TAG_SHARD";
inline constexpr const char* kTagShardExpression = "tags of shard %0 among shards %1";

std::vector<std::string> tag_shard_filter_parameters(int shard, ShardMask alive);

// True when `cdr` (a serialized uwb_msgs/msg/RangeArray with its encapsulation) holds an
// anchor-tag range of a tag that `shard` serves among `alive`. False for anything else: a round of
// anchor-anchor ranges, no ranges, bytes that are not a RangeArray.
bool serves_any_tag(const uint8_t* cdr, std::size_t size, int shard, ShardMask alive);

// Registers the filter's factory on `participant` (again is harmless). Every uwb::dds::Participant
// does it; an application's own participant that writes /uwb/ranges can call it too.
void register_tag_shard_filter(eprosima::fastdds::dds::DomainParticipant* participant);

}  // namespace uwb::dds
