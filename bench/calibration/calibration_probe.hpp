// The bench's side of one calibration request to a real uwb_calibrator: publishes START and
// times what comes back. With an answer round, the probe plays the bridge: it publishes that round
// the moment the request's MEASURING status arrives (the software part alone); without one, the
// round comes from elsewhere (uwb_bridge over uwb_sim's emulated TIERS firmware) and the probe
// only notes when it went by on /uwb/ranges.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

#include "uwb/dds/reader.hpp"
#include "uwb/dds/writer.hpp"

namespace uwb::bench {

// Microseconds from the START write.
struct RequestTiming {
  double measuring_us = 0;  // the MEASURING status received
  double round_us = 0;      // the round published (answer) or seen on /uwb/ranges
  double map_us = 0;        // the AnchorMap with the request's id received
};

class CalibrationProbe {
 public:
  // `watch_ranges`: subscribe to /uwb/ranges to note when another participant's round goes by.
  CalibrationProbe(dds::Participant& participant, bool watch_ranges);
  CalibrationProbe(const CalibrationProbe&) = delete;
  CalibrationProbe& operator=(const CalibrationProbe&) = delete;

  // True once `command_readers` command readers (the calibrator's, the bridge's), the status and
  // map writers and the calibrator's range reader (answering) or the bridge's range writer
  // (watching) have matched ours.
  bool wait_matched(int command_readers, std::chrono::milliseconds timeout);

  // One request: START with `request_id`; `answer` (round id set to request_id) published on
  // MEASURING, or nullptr. nullopt with `why` set on FAILED or timeout.
  std::optional<RequestTiming> request(uint32_t request_id, const uwb_msgs::msg::RangeArray* answer,
                                       std::chrono::milliseconds timeout, std::string& why);

 private:
  using Clock = std::chrono::steady_clock;
  void on_status(const uwb_msgs::msg::CalibrationStatus& s);
  void on_map(const uwb_msgs::msg::AnchorMap& m);
  void on_ranges(const uwb_msgs::msg::RangeArray& r);

  std::mutex mutex_;
  std::condition_variable done_;
  uint32_t request_id_ = 0;
  uwb_msgs::msg::RangeArray answer_;
  bool answering_ = false;
  Clock::time_point start_, measuring_, round_, map_;
  std::string failure_;

  dds::Writer<uwb_msgs::msg::CalibrationCommandPubSubType> commands_;
  dds::Writer<uwb_msgs::msg::RangeArrayPubSubType> rounds_;
  dds::Reader<uwb_msgs::msg::CalibrationStatusPubSubType> status_;
  dds::Reader<uwb_msgs::msg::AnchorMapPubSubType> maps_;
  std::unique_ptr<dds::Reader<uwb_msgs::msg::RangeArrayPubSubType>> ranges_;  // watching only
};

}  // namespace uwb::bench
