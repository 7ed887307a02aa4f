// A topic's offered QoS as rosbag2 keeps it: `offered_qos_profiles` in the topics table and in
// metadata.yaml is a YAML list of rmw QoS profiles, one per publisher ("- history: 1\n  depth:
// 10\n  reliability: 1\n  durability: 2\n  deadline: ..."). The numbers are rmw's enums; the
// durations that rosbag2 (Humble) writes for "infinite" are the defaults here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace uwb::bag {

enum class History { SystemDefault = 0, KeepLast = 1, KeepAll = 2, Unknown = 3 };
enum class Reliability { SystemDefault = 0, Reliable = 1, BestEffort = 2, Unknown = 3 };
enum class Durability { SystemDefault = 0, TransientLocal = 1, Volatile = 2, Unknown = 3 };
enum class Liveliness { SystemDefault = 0, Automatic = 1, ManualByNode = 2, ManualByTopic = 3, Unknown = 4 };

struct QosDuration {
  int64_t sec = 9223372036;   // rmw's RMW_DURATION_INFINITE as rosbag2 (Humble) writes it
  int64_t nsec = 854775807;
  bool operator==(const QosDuration& o) const { return sec == o.sec && nsec == o.nsec; }
};

struct QosProfile {
  History history = History::KeepLast;
  int64_t depth = 10;
  Reliability reliability = Reliability::Reliable;
  Durability durability = Durability::Volatile;
  QosDuration deadline;
  QosDuration lifespan;
  Liveliness liveliness = Liveliness::Automatic;
  QosDuration liveliness_lease_duration;
  bool avoid_ros_namespace_conventions = false;
};

// rosbag2's text for these profiles (empty list: empty string).
std::string offered_qos_profiles_yaml(const std::vector<QosProfile>& profiles);
// The profiles of that text (empty text: none). Throws BagError("<what>: offered_qos_profiles: ...").
std::vector<QosProfile> parse_offered_qos_profiles(const std::string& yaml, const std::string& what);

}  // namespace uwb::bag
