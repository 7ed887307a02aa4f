// The localizer's tag fixes on /tf (docs/interfaces.md, TF frames and RViz markers): with
// tf.tags, each fix as the transform <network> -> <network>/tag_<hex4>, stamped with the fix, at
// most tf.max_rate_hz per tag (uwb::viz::RateLimiter); the conversion is uwb::viz::tag_transform.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>

#include <Eigen/Core>

#include <builtin_interfaces/msg/Time.h>
#include <tf2_msgs/msg/TFMessagePubSubTypes.h>

#include "uwb/config/deployment.hpp"
#include "uwb/dds/writer.hpp"
#include "uwb/viz/rate_limiter.hpp"

namespace uwb::localizer_node {

class TagTf {
 public:
  // Throws std::runtime_error when DDS refuses the writer (e.g. DDS Security permissions).
  TagTf(dds::Participant& participant, const config::Deployment& deployment);

  // A fix of `tag` just published; true when it went out on /tf (false: rate-limited).
  bool on_fix(uint16_t tag, const builtin_interfaces::msg::Time& stamp, const Eigen::Vector3d& position);

 private:
  const std::string network_;
  std::mutex mutex_;  // guards limiter_
  viz::RateLimiter limiter_;
  dds::Writer<tf2_msgs::msg::TFMessagePubSubType> writer_;
};

}  // namespace uwb::localizer_node
