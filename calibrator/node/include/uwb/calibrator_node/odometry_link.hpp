// The odometry side of the calibrator participant (calibrator.odometry, anchors[].odometry_topic).
//
// One nav_msgs/msg/Odometry reader per anchor robot feeds an AnchorPropagator (uwb::propagation)
// with the increments between consecutive odometry poses; every new calibration resets it. tick(),
// called by the calibrator's timer, publishes the propagated map on /uwb/anchors/propagated (same
// calibration_id as the map it came from) and says when the propagated uncertainty calls for a new
// round. All plain forwarding: the model lives in uwb::propagation.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>

#include "uwb/calibrator_node/state_file.hpp"
#include "uwb/config/deployment.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/writer.hpp"
#include "uwb/propagation/anchor_propagator.hpp"

namespace uwb::calibrator_node {

class AnchorViz;

struct OdometryStats {
  uint64_t messages = 0;         // odometry samples received
  uint64_t rejected = 0;         // samples the propagator refused (non-finite, bad covariance)
  uint64_t before_map = 0;       // samples before the first map (they only set the starting pose)
  uint64_t propagated_maps = 0;  // maps published on /uwb/anchors/propagated
  double max_sigma_m = 0.0;      // largest propagated 1-sigma axis now (+inf without a map)
};

class OdometryLink {
 public:
  using Clock = std::chrono::steady_clock;

  // Subscribes every anchors[].odometry_topic of the deployment. Throws std::invalid_argument on
  // bad calibrator.odometry options, std::runtime_error when DDS refuses an entity. `viz` (may be
  // null; must outlive this) gets every propagated map published, for markers and /tf.
  OdometryLink(dds::Participant& participant, const config::Deployment& deployment, AnchorViz* viz = nullptr);
  ~OdometryLink();
  OdometryLink(const OdometryLink&) = delete;
  OdometryLink& operator=(const OdometryLink&) = delete;

  // A new calibrated (or restored) map.
  void on_map(const StoredMap& map);

  // Publishes the propagated map when it changed and publish_period_s has passed. Returns why a
  // round is due ("anchor 3: 0.17 m > 0.15 m"), or an empty string.
  std::string tick(Clock::time_point now);

  OdometryStats stats() const;

 private:
  void on_odometry(uint16_t anchor_id, const nav_msgs::msg::Odometry& odometry);
  void publish_propagated();  // under mutex_

  const config::OdometryConfig options_;
  const std::string network_;
  mutable std::mutex mutex_;  // guards everything below but the DDS entities
  propagation::AnchorPropagator propagator_;
  std::map<uint16_t, propagation::OdometryPose> last_pose_;
  StoredMap last_map_;  // the calibrated map the propagation started from
  bool changed_ = false;
  Clock::time_point last_publish_{};
  OdometryStats stats_;
  AnchorViz* const viz_;

  dds::Writer<uwb_msgs::msg::AnchorMapPubSubType> writer_;
  // Readers last: they call back as soon as they exist, and stop first on destruction.
  std::vector<std::unique_ptr<dds::Reader<nav_msgs::msg::OdometryPubSubType>>> readers_;
};

}  // namespace uwb::calibrator_node
