// The calibrator participant: inter-anchor ranges in, anchor maps out (docs/interfaces.md, Calibration behaviour).
//
// START on /uwb/calibration/command: status MEASURING (the bridge writes `S` to the origin
// anchor's device), then the round arrives on /uwb/ranges: SOLVING, then one AnchorMap with the
// command's request_id and DONE — or FAILED with the reason (degenerate geometry, too few
// anchors, no ranges within calibrator.round_timeout_s, with the cause the origin anchor's bridge
// reports on /diagnostics). A START repeated with the request_id of one already taken is ignored
// (uwb_ctl repeats START until it is answered). A round published by anyone (round != 0)
// is solved too and published with request_id 0. Every calibrator.period_s the node asks for a
// round itself (START with request_id 0). The tags' streamed ranges (round 0) refine the map.
//
// A shell: the coordinator decides what a command or a round does, the MapKeeper holds the map
// (and the state file's copy of it); this class converts messages, runs the round solver and
// publishes. The last map is kept in calibrator.state_file and republished on start, and
// calibration_id keeps increasing across restarts.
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
#include "uwb/calibrator_node/coordinator.hpp"
#include "uwb/calibrator_node/map_keeper.hpp"
#include "uwb/calibrator_node/node_options.hpp"
#include "uwb/calibrator_node/odometry_link.hpp"
#include "uwb/calibrator_node/state_file.hpp"
#include "uwb/config/deployment.hpp"
#include "uwb/dds/diagnostics.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/writer.hpp"

namespace uwb::calibrator_node {

class CalibratorNode {
 public:
  // Throws std::runtime_error when the state file exists but cannot be read.
  CalibratorNode(dds::Participant& participant, const config::Deployment& deployment);
  ~CalibratorNode();
  CalibratorNode(const CalibratorNode&) = delete;
  CalibratorNode& operator=(const CalibratorNode&) = delete;

  Stats stats() const;
  KeeperStats keeper_stats() const { return keeper_.stats(); }
  // Odometry propagation counters; nullopt without anchors[].odometry_topic.
  std::optional<OdometryStats> odometry_stats() const;

 private:
  using Clock = std::chrono::steady_clock;

  // The handlers convert messages, ask the coordinator (under mutex_) and carry out its actions.
  void on_command(const uwb_msgs::msg::CalibrationCommand& cmd);
  void on_diagnostics(const diagnostic_msgs::msg::DiagnosticArray& diagnostics);
  void on_ranges(const uwb_msgs::msg::RangeArray& ranges);
  void on_round(const uwb_msgs::msg::RangeArray& round);
  void on_tag_ranges(const uwb_msgs::msg::RangeArray& ranges);
  void start();  // the state file's map or the survey, before any reader exists
  void finish_round(uint32_t round, uint32_t request_id, const std::vector<calibration::PairRange>& pairs,
                    double stamp_s, calibration::Result result);
  void run_timer();
  bool wait_tick();  // false once stopping
  void carry_out(const Coordinator::Actions& actions);  // never with mutex_ held
  template <typename F>
  auto locked(F&& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    return f();
  }

  void keep_and_publish(const StoredMap& map);  // with publish_mutex_ held
  void publish_map(const StoredMap& map);       // the wire, /tf and markers, the odometry link
  // Never with mutex_ held (it takes it to remember the last outcome for the diagnostics).
  void publish_status(uint32_t request_id, uint8_t state, float progress, const std::string& message);
  std::vector<dds::Diagnostic> diagnostics();
  void request_round();  // START with request_id 0 (periodic, or the odometry trigger)

  const config::Deployment deployment_;
  const std::vector<calibration::AnchorSpec> specs_;
  calibration::Calibrator solver_;  // used under solve_mutex_
  MapKeeper keeper_;                // thread-safe itself

  // Held from a map's calibration_id to its publication (before mutex_): a round's map (the solve
  // thread) and a refined one (the range reader's thread) reach the state file and the wire in
  // the order of their ids.
  std::mutex publish_mutex_;
  mutable std::mutex mutex_;  // guards everything below but solver_
  std::mutex solve_mutex_;
  Coordinator coordinator_;
  std::string last_failure_;  // of the last FAILED; cleared by DONE
  bool stopping_ = false;
  std::condition_variable wake_;

  dds::Writer<uwb_msgs::msg::CalibrationStatusPubSubType> status_writer_;
  dds::Writer<uwb_msgs::msg::AnchorMapPubSubType> map_writer_;
  dds::Writer<uwb_msgs::msg::CalibrationCommandPubSubType> command_writer_;  // periodic START
  AnchorViz viz_;  // every map published as RViz markers and /tf frames; before odometry_, which uses it
  std::unique_ptr<OdometryLink> odometry_;  // with anchors[].odometry_topic only
  std::thread timer_;
  std::unique_ptr<dds::DiagnosticsPublisher> diagnostics_;
  // Created last, once the first map is out (they call back as soon as they exist); stopped first.
  std::unique_ptr<dds::Reader<uwb_msgs::msg::CalibrationCommandPubSubType>> command_reader_;
  std::unique_ptr<dds::Reader<uwb_msgs::msg::RangeArrayPubSubType>> range_reader_;
  std::unique_ptr<dds::Reader<diagnostic_msgs::msg::DiagnosticArrayPubSubType>> diagnostics_reader_;
};

}  // namespace uwb::calibrator_node
