#include "uwb/localizer_node/tag_tf.hpp"

#include <chrono>

#include "uwb/dds/topics.hpp"
#include "uwb/viz/transforms.hpp"

namespace uwb::localizer_node {

TagTf::TagTf(dds::Participant& participant, const config::Deployment& deployment)
    : network_(deployment.network), limiter_(deployment.tf.max_rate_hz), writer_(participant, dds::kTf) {}

bool TagTf::on_fix(uint16_t tag, const builtin_interfaces::msg::Time& stamp, const Eigen::Vector3d& position) {
  if (!writer_.has_readers()) return false;  // /tf is volatile: nobody would get it
  const double now_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!limiter_.pass(tag, now_s)) return false;
  }
  const tf2_msgs::msg::TFMessage message = viz::tag_transform(tag, position, network_, stamp);
  if (message.transforms().empty()) return false;
  return writer_.publish(message);
}

}  // namespace uwb::localizer_node
