#include "uwb/calibrator_node/anchor_viz.hpp"

#include <chrono>

#include "uwb/dds/stamp.hpp"
#include "uwb/dds/topics.hpp"
#include "uwb/viz/anchor_markers.hpp"
#include "uwb/viz/transforms.hpp"

namespace uwb::calibrator_node {

std::vector<viz::MapAnchor> viz_anchors(const StoredMap& map, const config::Deployment& deployment) {
  std::vector<viz::MapAnchor> out;
  for (const auto& a : map.anchors) {
    viz::MapAnchor v;
    v.id = a.id;
    v.position = a.position;
    v.covariance = a.covariance;
    // A propagated map's estimates do not carry is_fixed; the deployment says which are fixed.
    const int index = deployment.anchor_index(a.id);
    v.fixed = a.is_fixed || (index >= 0 && deployment.anchors[static_cast<size_t>(index)].fixed);
    out.push_back(v);
  }
  return out;
}

AnchorViz::AnchorViz(dds::Participant& participant, const config::Deployment& deployment)
    : deployment_(deployment), marker_writer_(participant, dds::kAnchorMarkers) {
  if (!deployment.tf.anchors) return;
  tf_writer_ = std::make_unique<dds::Writer<tf2_msgs::msg::TFMessagePubSubType>>(participant, dds::kTf);
  tf_thread_ = std::thread([this] { run_tf(); });
}

AnchorViz::~AnchorViz() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (tf_thread_.joinable()) tf_thread_.join();
}

void AnchorViz::on_map(const StoredMap& map, const builtin_interfaces::msg::Time& stamp, bool propagated) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (propagated && have_calibrated_ && map.calibration_id < calibration_id_) return;
  if (!propagated) {
    have_calibrated_ = true;
    calibration_id_ = map.calibration_id;
  }
  anchors_ = viz_anchors(map, deployment_);
  // Published under the lock: markers go out in the order the maps were taken, so the DELETEs
  // always refer to what RViz shows.
  marker_writer_.publish(viz::anchor_markers(anchors_, shown_, deployment_.network, stamp));
  shown_ = viz::shown_ids(anchors_);
}

void AnchorViz::run_tf() {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / deployment_.tf.max_rate_hz));
  std::unique_lock<std::mutex> lock(mutex_);
  auto next = Clock::now();
  while (true) {
    wake_.wait_until(lock, next, [this] { return stopping_; });
    if (stopping_) return;
    const auto now = Clock::now();
    next = next + period > now ? next + period : now + period;  // no burst after a stall
    if (anchors_.empty()) continue;
    const tf2_msgs::msg::TFMessage message = viz::anchor_transforms(anchors_, deployment_.network, dds::now_stamp());
    lock.unlock();
    tf_writer_->publish(message);
    lock.lock();
  }
}

}  // namespace uwb::calibrator_node
