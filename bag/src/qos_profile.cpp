#include "uwb/bag/qos_profile.hpp"

#include <yaml-cpp/yaml.h>

#include "uwb/bag/bag_error.hpp"

namespace uwb::bag {
namespace {

YAML::Node duration_node(const QosDuration& d) {
  YAML::Node n;
  n["sec"] = d.sec;
  n["nsec"] = d.nsec;
  return n;
}

// An rmw enum value in 0..max, or BagError naming the key.
template <typename Enum>
Enum enum_value(const YAML::Node& profile, const char* key, int max, Enum fallback, const std::string& what) {
  const YAML::Node v = profile[key];
  if (!v) return fallback;
  const int i = v.as<int>();
  if (i < 0 || i > max) throw BagError(what + ": offered_qos_profiles: " + key + " " + std::to_string(i) + " is not an rmw value");
  return static_cast<Enum>(i);
}

QosDuration duration_value(const YAML::Node& profile, const char* key) {
  QosDuration d;
  const YAML::Node v = profile[key];
  if (!v) return d;
  if (v["sec"]) d.sec = v["sec"].as<int64_t>();
  if (v["nsec"]) d.nsec = v["nsec"].as<int64_t>();
  return d;
}

QosProfile profile_of(const YAML::Node& n, const std::string& what) {
  if (!n.IsMap()) throw BagError(what + ": offered_qos_profiles: a profile is not a map");
  QosProfile p;
  p.history = enum_value(n, "history", 3, p.history, what);
  if (n["depth"]) p.depth = n["depth"].as<int64_t>();
  if (p.depth < 0) throw BagError(what + ": offered_qos_profiles: negative depth");
  p.reliability = enum_value(n, "reliability", 3, p.reliability, what);
  p.durability = enum_value(n, "durability", 3, p.durability, what);
  p.deadline = duration_value(n, "deadline");
  p.lifespan = duration_value(n, "lifespan");
  p.liveliness = enum_value(n, "liveliness", 4, p.liveliness, what);
  p.liveliness_lease_duration = duration_value(n, "liveliness_lease_duration");
  if (n["avoid_ros_namespace_conventions"])
    p.avoid_ros_namespace_conventions = n["avoid_ros_namespace_conventions"].as<bool>();
  return p;
}

}  // namespace

std::string offered_qos_profiles_yaml(const std::vector<QosProfile>& profiles) {
  if (profiles.empty()) return "";
  YAML::Node list(YAML::NodeType::Sequence);
  for (const QosProfile& p : profiles) {
    YAML::Node n;
    n["history"] = static_cast<int>(p.history);
    n["depth"] = p.depth;
    n["reliability"] = static_cast<int>(p.reliability);
    n["durability"] = static_cast<int>(p.durability);
    n["deadline"] = duration_node(p.deadline);
    n["lifespan"] = duration_node(p.lifespan);
    n["liveliness"] = static_cast<int>(p.liveliness);
    n["liveliness_lease_duration"] = duration_node(p.liveliness_lease_duration);
    n["avoid_ros_namespace_conventions"] = p.avoid_ros_namespace_conventions;
    list.push_back(n);
  }
  YAML::Emitter out;
  out << list;
  return out.c_str();
}

std::vector<QosProfile> parse_offered_qos_profiles(const std::string& yaml, const std::string& what) {
  std::vector<QosProfile> profiles;
  if (yaml.empty()) return profiles;
  try {
    const YAML::Node root = YAML::Load(yaml);
    if (root.IsNull()) return profiles;
    if (!root.IsSequence()) throw BagError(what + ": offered_qos_profiles: not a list of profiles");
    for (const YAML::Node& n : root) profiles.push_back(profile_of(n, what));
  } catch (const YAML::Exception& e) {
    throw BagError(what + ": offered_qos_profiles: " + e.msg);
  }
  return profiles;
}

}  // namespace uwb::bag
