// The bridge participant: owns the serial devices of the deployment's `devices:` (or the subset
// given), speaks their DWM1001 protocols, publishes every calibration round and every tag update
// on /uwb/ranges, and executes START/ABORT from /uwb/calibration/command on the device of the
// origin anchor (the first of `anchors:`), writing `S`. Devices come and go: a missing or
// unplugged port is reopened with backoff; the bridge never stops because of a device.
// A START while the origin's device is reconnecting is held and written when it is back (within the
// round timeout). Every device's health goes to /diagnostics once a second and at every change.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

#include "uwb/bridge/device_health.hpp"
#include "uwb/bridge/device_runner.hpp"
#include "uwb/bridge/device_settings.hpp"
#include "uwb/bridge/poll_loop.hpp"
#include "uwb/config/deployment.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/writer.hpp"

namespace uwb::bridge_node {

struct Stats {
  uint64_t rounds_published = 0;       // RangeArray with round != 0
  uint64_t tag_updates_published = 0;  // RangeArray with round 0
  uint64_t publish_failures = 0;
  uint64_t starts = 0;                 // START commands executed (S written)
  uint64_t starts_held = 0;            // START held while the device was reconnecting
  uint64_t starts_refused = 0;         // START while a round was running (it joins that round)
  uint64_t starts_repeated = 0;        // START of a request already taken (ignored)
  uint64_t round_failures = 0;         // a requested round that did not come
  uint64_t tlv_switches = 0;           // pans-shell devices found in TLV mode and switched to TLV
  uint64_t unknown_commands = 0;       // command codes other than START and ABORT (ignored)
};

class BridgeNode {
 public:
  // `ports`: only these devices of `devices:` (their port paths); empty = all of them.
  // std::invalid_argument with a one-line reason when a port is not in the file or a device's
  // settings cannot work.
  BridgeNode(dds::Participant& participant, const config::Deployment& deployment,
             const std::vector<std::string>& ports = {});
  ~BridgeNode();
  BridgeNode(const BridgeNode&) = delete;
  BridgeNode& operator=(const BridgeNode&) = delete;

  Stats stats() const;
  // One line per device: "port: state (detail)".
  std::vector<std::string> device_summaries() const;

 private:
  struct Device {
    bridge::DeviceSettings settings;
    std::unique_ptr<bridge::DeviceRunner> runner;
    std::string summary;  // last status line
    bridge::DeviceStatus status;
    std::optional<bridge::TimePoint> last_range;
    std::string last_start;  // the origin: what became of the last START
  };

  void run();
  void on_command(const uwb_msgs::msg::CalibrationCommand& cmd);
  void handle_events(Device& device);
  void start_round(uint32_t request);
  void publish_diagnostics_if_due(bridge::TimePoint now);
  void publish(const bridge::RangeBatch& batch);
  // Tag updates (round 0) read in one pass of the loop go out as one RangeArray, at most one update
  // per initiator in it: with many devices on one bridge, one DDS sample per pass instead of one per
  // device (the localizer takes each initiator's ranges as one update).
  void add_tag_update(const bridge::RangeBatch& batch);
  void flush_tag_updates();
  static void append(uwb_msgs::msg::RangeArray& out, const bridge::RangeBatch& batch);

  const std::string network_;
  std::vector<Device> devices_;
  Device* origin_ = nullptr;  // the tiers-autocal device of the first anchor, if this bridge has it
  bridge::PollLoop loop_;

  mutable std::mutex mutex_;  // guards stats_ and Device::summary
  Stats stats_;
  std::atomic<bool> stopping_{false};

  dds::Writer<uwb_msgs::msg::RangeArrayPubSubType> range_writer_;
  dds::Writer<diagnostic_msgs::msg::DiagnosticArrayPubSubType> diagnostics_writer_;
  bridge::TimePoint last_diagnostics_{};  // loop thread only, as the two below
  bool diagnostics_due_ = true;
  uint32_t last_request_ = 0;            // the last START taken (a repeat of it is ignored)
  uwb_msgs::msg::RangeArray pending_;      // tag updates of this pass (loop thread only)
  std::vector<uint16_t> pending_initiators_;
  std::thread thread_;
  dds::Reader<uwb_msgs::msg::CalibrationCommandPubSubType> command_reader_;
};

}  // namespace uwb::bridge_node
