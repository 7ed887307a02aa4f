// The calibrator participant: inter-anchor ranges in, anchor maps out (docs/interfaces.md, Calibration behaviour).
//
// START on /uwb/calibration/command: status MEASURING (the bridge writes `S` to the origin
// anchor's device), then the round arrives on /uwb/ranges: SOLVING, then one AnchorMap with the
// command's request_id and DONE — or FAILED with the reason (degenerate geometry, too few
// anchors, no ranges within calibrator.round_timeout_s, with the cause the origin anchor's bridge
// reports on /diagnostics). A START repeated with the request_id of one already taken is ignored
// (uwb_ctl repeats START until it is answered). A round published by anyone (round != 0)
// is solved too and published with request_id 0. Every calibrator.period_s the node asks for a
// round itself (START with request_id 0). The last map is kept in calibrator.state_file and
// republished on start, and calibration_id keeps increasing across restarts.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h>
#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

#include "uwb/calibration/calibrator.hpp"
#include "uwb/calibrator_node/anchor_viz.hpp"
#include "uwb/calibrator_node/odometry_link.hpp"
#include "uwb/calibrator_node/origin_device_watch.hpp"
#include "uwb/calibrator_node/state_file.hpp"
#include "uwb/config/deployment.hpp"
#include "uwb/dds/diagnostics.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/writer.hpp"

namespace uwb::calibrator_node {

struct Stats {
  uint64_t commands = 0;         // START/ABORT received
  uint64_t unknown_commands = 0; // other command codes (refused with FAILED)
  uint64_t rounds = 0;           // inter-anchor rounds received
  uint64_t maps = 0;             // AnchorMaps published
  uint64_t failures = 0;         // FAILED statuses published
  uint64_t timeouts = 0;         // START without a round in time
  uint64_t repeated_starts = 0;  // START with the request_id of one already taken (ignored)
  uint64_t ranges_dropped = 0;   // invalid, unknown-id or self ranges left out of rounds
  uint64_t stale_rounds = 0;     // rounds stamped at or before the last one taken (dropped)
  uint64_t odometry_triggers = 0; // rounds requested because the propagated uncertainty grew
  uint32_t calibration_id = 0;   // of the last map
};

// The deployment's anchors and calibrator: section as the library wants them.
std::vector<calibration::AnchorSpec> anchor_specs(const config::Deployment& deployment);
calibration::Options calibration_options(const config::Deployment& deployment);

class CalibratorNode {
 public:
  // Throws std::runtime_error when the state file exists but cannot be read.
  CalibratorNode(dds::Participant& participant, const config::Deployment& deployment);
  ~CalibratorNode();
  CalibratorNode(const CalibratorNode&) = delete;
  CalibratorNode& operator=(const CalibratorNode&) = delete;

  Stats stats() const;
  // Odometry propagation counters; nullopt without anchors[].odometry_topic.
  std::optional<OdometryStats> odometry_stats() const;

 private:
  using Clock = std::chrono::steady_clock;
  enum class Phase { Idle, Measuring, Solving };

  void on_command(const uwb_msgs::msg::CalibrationCommand& cmd);
  bool already_taken(uint32_t request_id);  // called with mutex_ held
  void on_diagnostics(const diagnostic_msgs::msg::DiagnosticArray& diagnostics);
  void on_round(const uwb_msgs::msg::RangeArray& round);
  bool take_round_stamp(const uwb_msgs::msg::RangeArray& round);
  StoredMap accept_map(const calibration::Result& result, uint32_t request_id);
  void keep_and_publish(const StoredMap& map);
  void start_request(uint32_t request_id, uint16_t measurements_per_pair, std::unique_lock<std::mutex>& lock);
  void run_timer();
  // Never with mutex_ held (it takes it to remember the last outcome for the diagnostics).
  void publish_status(uint32_t request_id, uint8_t state, float progress, const std::string& message);
  std::vector<dds::Diagnostic> diagnostics();
  void publish_map(const StoredMap& map);
  void request_round();  // START with request_id 0 (periodic, or the odometry trigger)
  bool commands_settled(Clock::time_point now);  // called with mutex_ held, by run_timer
  void restore_state();
  double expected_round_s(uint16_t measurements_per_pair) const;

  const config::Deployment deployment_;
  const std::vector<calibration::AnchorSpec> specs_;
  calibration::Calibrator solver_;  // used under solve_mutex_

  mutable std::mutex mutex_;  // guards everything below but solver_
  std::mutex solve_mutex_;
  Phase phase_ = Phase::Idle;
  uint32_t request_id_ = 0;
  uint16_t measurements_per_pair_ = 0;
  Clock::time_point measuring_since_{};
  Clock::time_point last_round_{Clock::now()};
  // Command readers matched (ours included), and since when that number holds: a periodic START
  // waits for a steady number above ours (commands_settled), since a START published before the
  // bridge's reader matched is lost (the topic is volatile).
  int command_readers_ = 0;
  Clock::time_point command_readers_since_{Clock::now()};
  double last_round_stamp_s_ = 0.0;  // header stamp of the last round taken (0: none yet)
  std::optional<StoredMap> last_map_;
  std::vector<uint32_t> taken_requests_;  // the last START request_ids taken (not 0)
  OriginDeviceWatch origin_watch_;
  std::string last_failure_;  // of the last FAILED; cleared by DONE
  Stats stats_;
  bool stopping_ = false;
  std::condition_variable wake_;

  dds::Writer<uwb_msgs::msg::CalibrationStatusPubSubType> status_writer_;
  dds::Writer<uwb_msgs::msg::AnchorMapPubSubType> map_writer_;
  dds::Writer<uwb_msgs::msg::CalibrationCommandPubSubType> command_writer_;  // periodic START
  AnchorViz viz_;  // every map published as RViz markers and /tf frames; before odometry_, which uses it
  std::unique_ptr<OdometryLink> odometry_;  // with anchors[].odometry_topic only
  std::thread timer_;
  std::unique_ptr<dds::DiagnosticsPublisher> diagnostics_;  // created last in the constructor
  // Readers last: they call back as soon as they exist, and stop first on destruction.
  dds::Reader<uwb_msgs::msg::CalibrationCommandPubSubType> command_reader_;
  dds::Reader<uwb_msgs::msg::RangeArrayPubSubType> range_reader_;
  dds::Reader<diagnostic_msgs::msg::DiagnosticArrayPubSubType> diagnostics_reader_;
};

}  // namespace uwb::calibrator_node
