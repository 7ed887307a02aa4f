#include "uwb/calibrator_node/odometry_link.hpp"

#include "uwb/calibrator_node/anchor_viz.hpp"
#include "uwb/calibrator_node/map_message.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "uwb/dds/convert.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/topics.hpp"

namespace uwb::calibrator_node {
namespace {

propagation::PropagatorOptions propagator_options(const config::OdometryConfig& c) {
  propagation::PropagatorOptions o;
  o.scale_sigma = c.scale_sigma;
  o.heading_drift_sigma_rad = c.heading_drift_sigma_rad;
  o.trigger_sigma_m = c.trigger_sigma_m;
  return o;
}

propagation::OdometryPose pose_of(const nav_msgs::msg::Odometry& m) {
  propagation::OdometryPose p;
  p.x = m.pose().pose().position().x();
  p.y = m.pose().pose().position().y();
  p.covariance = m.pose().covariance();
  return p;
}

// Largest 1-sigma axis of an anchor's xy covariance.
double sigma_xy(const Eigen::Matrix3d& c) {
  const double a = c(0, 0), b = c(0, 1), d = c(1, 1);
  const double largest = 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  return std::sqrt(std::max(0.0, largest));
}

}  // namespace

OdometryLink::OdometryLink(dds::Participant& participant, const config::Deployment& deployment, AnchorViz* viz)
    : options_(deployment.calibrator.odometry),
      network_(deployment.network),
      propagator_(propagator_options(deployment.calibrator.odometry)),
      viz_(viz),
      writer_(participant, dds::kAnchorsPropagated) {
  for (const auto& a : deployment.anchors) {
    if (a.odometry_topic.empty()) continue;
    const uint16_t id = a.id;
    readers_.push_back(std::make_unique<dds::Reader<nav_msgs::msg::OdometryPubSubType>>(
        participant, a.odometry_topic, dds::kOdometryProfile,
        [this, id](const nav_msgs::msg::Odometry& m) { on_odometry(id, m); }));
    spdlog::info("anchor {}: odometry from {} (nav_msgs/msg/Odometry)", id, a.odometry_topic);
  }
}

OdometryLink::~OdometryLink() {
  readers_.clear();  // no callback runs once the readers are gone
}

void OdometryLink::on_map(const StoredMap& map) {
  std::vector<propagation::AnchorState> states;
  for (const auto& a : map.anchors) states.push_back({a.id, a.position, a.covariance});
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string why = propagator_.on_calibration(states);
  if (!why.empty()) {
    spdlog::warn("map {}: not taken for odometry propagation: {}", map.calibration_id, why);
    return;
  }
  last_map_ = map;
  changed_ = false;  // the map itself is on /uwb/anchors already
  if (propagator_.heading_known())
    spdlog::info("map {}: odometry heading {:.2f} deg (1-sigma {:.2f} deg)", map.calibration_id,
                 propagator_.heading_rad() * 180.0 / M_PI, propagator_.heading_sigma_rad() * 180.0 / M_PI);
}

void OdometryLink::on_odometry(uint16_t anchor_id, const nav_msgs::msg::Odometry& m) {
  const propagation::OdometryPose pose = pose_of(m);
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.messages;
  auto last = last_pose_.find(anchor_id);
  if (last == last_pose_.end()) {
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y)) {
      ++stats_.rejected;
      return;
    }
    last_pose_[anchor_id] = pose;
    return;
  }
  std::string why;
  const auto increment = propagation::increment_between(anchor_id, last->second, pose, options_.floor_sigma_m, &why);
  if (!increment) {
    ++stats_.rejected;
    spdlog::warn("anchor {}: odometry sample dropped: {}", anchor_id, why);
    return;  // keep the last good pose: the next good sample spans the gap
  }
  last->second = pose;
  if (!propagator_.has_map()) {
    ++stats_.before_map;
    return;
  }
  why = propagator_.on_odometry(*increment);
  if (!why.empty()) {
    ++stats_.rejected;
    spdlog::warn("anchor {}: odometry sample dropped: {}", anchor_id, why);
    return;
  }
  changed_ = true;
}

std::string OdometryLink::tick(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!propagator_.has_map()) return "";
  if (changed_ && now - last_publish_ >= std::chrono::duration<double>(options_.publish_period_s)) {
    publish_propagated();
    last_publish_ = now;
    changed_ = false;
  }
  if (!propagator_.recalibration_due()) return "";
  const auto anchors = propagator_.propagated();
  const propagation::AnchorState* worst = &anchors.front();
  for (const auto& a : anchors)
    if (sigma_xy(a.covariance) > sigma_xy(worst->covariance)) worst = &a;
  return fmt::format("anchor {}: propagated 1-sigma {:.3f} m > {:g} m", worst->id, sigma_xy(worst->covariance),
                     options_.trigger_sigma_m);
}

void OdometryLink::publish_propagated() {
  // The calibrated map moved by odometry: the devices' range offsets do not move with the robots.
  StoredMap moved = last_map_;
  moved.request_id = 0;
  moved.anchors.clear();
  for (const auto& a : propagator_.propagated()) {
    calibration::AnchorEstimate e;
    e.id = a.id;
    e.position = a.position;
    e.covariance = a.covariance;
    for (const auto& c : last_map_.anchors)
      if (c.id == a.id) {
        e.range_offset = c.range_offset;
        e.range_offset_variance = c.range_offset_variance;
      }
    moved.anchors.push_back(e);
  }
  const uwb_msgs::msg::AnchorMap message = to_message(moved, network_);
  writer_.publish(message);
  if (viz_) viz_->on_map(moved, message.header().stamp(), true);
  ++stats_.propagated_maps;
}

OdometryStats OdometryLink::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  OdometryStats s = stats_;
  s.max_sigma_m = propagator_.max_sigma_m();
  return s;
}

}  // namespace uwb::calibrator_node
