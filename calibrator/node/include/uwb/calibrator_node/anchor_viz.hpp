// The calibrator's maps for tf2 and RViz (docs/interfaces.md, TF frames and RViz markers).
//
// Every map published, calibrated or propagated, goes out at once as markers on
// /uwb/anchors/markers (uwb::viz::anchor_markers: spheres, id labels, 2-sigma covariance
// ellipsoids, DELETEs for anchors that left). With tf.anchors the current map's anchor frames go
// out on /tf tf.max_rate_hz times a second, stamped when sent: tf2 does not extrapolate a frame
// past its last transform, so frames that move must be refreshed, and a tf2 listener that joins
// late (/tf is volatile) gets them within one period. The conversions are uwb::viz's; this class
// only keeps the last map and publishes.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <builtin_interfaces/msg/Time.h>
#include <tf2_msgs/msg/TFMessagePubSubTypes.h>
#include <visualization_msgs/msg/MarkerArrayPubSubTypes.h>

#include "uwb/calibrator_node/state_file.hpp"
#include "uwb/config/deployment.hpp"
#include "uwb/dds/writer.hpp"
#include "uwb/viz/map_anchor.hpp"

namespace uwb::calibrator_node {

// The anchors of a map as uwb::viz takes them.
std::vector<viz::MapAnchor> viz_anchors(const StoredMap& map, const config::Deployment& deployment);

class AnchorViz {
 public:
  // Throws std::runtime_error when DDS refuses a writer (e.g. DDS Security permissions).
  AnchorViz(dds::Participant& participant, const config::Deployment& deployment);
  ~AnchorViz();
  AnchorViz(const AnchorViz&) = delete;
  AnchorViz& operator=(const AnchorViz&) = delete;

  // A map just published, `stamp` its header's (the markers carry it). A propagated map of an
  // older calibration than the last calibrated map is ignored: the two are published by
  // different threads, and the older one must not replace the newer on screen.
  void on_map(const StoredMap& map, const builtin_interfaces::msg::Time& stamp, bool propagated);

 private:
  void run_tf();

  const config::Deployment deployment_;
  std::mutex mutex_;  // guards everything below but the writers
  std::condition_variable wake_;
  bool stopping_ = false;
  bool have_calibrated_ = false;
  uint32_t calibration_id_ = 0;          // of the last calibrated map
  std::vector<viz::MapAnchor> anchors_;  // of the last map taken
  std::vector<uint16_t> shown_;          // the anchors the markers show now

  dds::Writer<visualization_msgs::msg::MarkerArrayPubSubType> marker_writer_;
  std::unique_ptr<dds::Writer<tf2_msgs::msg::TFMessagePubSubType>> tf_writer_;  // with tf.anchors
  std::thread tf_thread_;                                                        // with tf.anchors
};

}  // namespace uwb::calibrator_node
