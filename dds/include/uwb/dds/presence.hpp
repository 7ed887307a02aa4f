// Members of a group that see each other come and go: each localizer shard says on
// /uwb/localizer/shards that it is there, and learns from the same topic which others are.
//
// A member that is ready announces itself (announce(), again every `period`): a sample naming
// its group and number. A member is alive while some writer of its number was heard from within
// `lease`; one killed, frozen or cut off is gone `lease` after its last announcement.
//
// Why samples and not the writers' DDS liveliness: Fast DDS 2.9 reports a lost AUTOMATIC liveliness
// only while a reader has a single remote writer; with two or more it stays silent until the
// participant's lease (20 s) ends (seen here with three shards; eProsima/Fast-DDS#4373).
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "uwb/dds/participant.hpp"
#include "uwb/dds/tag_shards.hpp"
#include "uwb/dds/topics.hpp"

namespace uwb::dds {

class Presence {
 public:
  using Clock = std::chrono::steady_clock;
  // Key-value pairs an announcement carries besides the member's number (what the member says).
  using Values = std::vector<std::pair<std::string, std::string>>;
  // `on_heard`, when given, is called (on a DDS thread, nothing held) after each announcement of
  // another member arrived.
  Presence(Participant& participant, const TopicSpec& topic, const std::string& group, int member, int members,
           Clock::duration lease, std::function<void()> on_heard = {});
  ~Presence();
  Presence(const Presence&) = delete;
  Presence& operator=(const Presence&) = delete;

  // Says this member is there (with `values`); call it at least twice per lease while it serves.
  void announce(const Values& values = {});
  // The other members heard from within the lease.
  ShardMask others_alive(Clock::time_point now) const;
  // The same, each with the values of its last announcement.
  std::map<int, Values> others_heard(Clock::time_point now) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uwb::dds
