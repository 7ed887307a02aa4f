// The public topics (docs/interfaces.md, DDS topics), in one place. ROS 2 names are what users type
// (`ros2 topic echo /uwb/anchors`); the wire name is the ROS 2 name with "rt" prefixed. Type names on
// the wire come from fastddsgen's -typeros2 (uwb_msgs::msg::dds_::AnchorMap_).
#pragma once

#include <cstdint>
#include <string>

namespace uwb::dds {

struct TopicSpec {
  const char* ros_name;  // "/uwb/anchors"
  const char* profile;   // XML profiles "<profile>_writer" / "<profile>_reader" in qos/uwb_profiles.xml
};

inline constexpr TopicSpec kRanges{"/uwb/ranges", "ranges"};
inline constexpr TopicSpec kCalibrationCommand{"/uwb/calibration/command", "calibration_command"};
inline constexpr TopicSpec kCalibrationStatus{"/uwb/calibration/status", "calibration_status"};
inline constexpr TopicSpec kAnchors{"/uwb/anchors", "anchors"};
inline constexpr TopicSpec kTags{"/uwb/tags", "tags"};
// Beside the contract: the last map propagated with the robots' odometry between calibrations
// (same type and calibration_id as the map it came from; published only with calibrator.odometry).
inline constexpr TopicSpec kAnchorsPropagated{"/uwb/anchors/propagated", "anchors_propagated"};
// Visualisation (docs/interfaces.md, TF frames and RViz markers): the anchors' and tags' frames
// for tf2 (tf2_msgs/msg/TFMessage; volatile, as tf2 listeners read it), and the anchor map as
// RViz markers (visualization_msgs/msg/MarkerArray; latched, so a late RViz gets it).
inline constexpr TopicSpec kTf{"/tf", "tf"};
inline constexpr TopicSpec kAnchorMarkers{"/uwb/anchors/markers", "anchor_markers"};
// Reader profile for each robot's nav_msgs/msg/Odometry (anchors[].odometry_topic): best effort, so
// both ROS 2 default (reliable) and SensorData (best-effort) odometry publishers match.
inline constexpr const char* kOdometryProfile = "odometry";
inline constexpr const char* kTagPoseProfile = "tag_pose";
// Every status transition for monitors (uwb_ctl): a reader profile "calibration_status_log_reader".
inline constexpr TopicSpec kCalibrationStatusLog{"/uwb/calibration/status", "calibration_status_log"};

// Beside the contract: device and node health, diagnostic_msgs/msg/DiagnosticArray as rqt_robot_monitor
// and the diagnostic aggregators read it. The bridge says here what the calibrator cannot know
// (a device unplugged, a START held), and the calibrator's FAILED message quotes it.
inline constexpr TopicSpec kDiagnostics{"/diagnostics", "diagnostics"};

// Beside the contract: each localizer shard's presence (localizer.shards > 1), a
// diagnostic_msgs/msg/DiagnosticStatus with hardware_id = network and values shard, shards; its
// liveliness lease tells the other shards within a fraction of a second that it is gone.
inline constexpr TopicSpec kLocalizerShards{"/uwb/localizer/shards", "localizer_shards"};

// "/uwb/anchors" -> "rt/uwb/anchors"
std::string wire_topic_name(const std::string& ros_name);
// "/uwb/tags/tag_00a3/pose" for tag 0x00A3 (lower-case hex, four digits).
std::string tag_pose_topic(uint16_t tag);

}  // namespace uwb::dds
