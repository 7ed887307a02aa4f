// A test's side of a uwb_calibrator under test: writes rounds (/uwb/ranges) and commands, and
// logs every AnchorMap and CalibrationStatus it receives. Shared by the calibrator end-to-end
// tests and the bad-input fault tests.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <uwb_msgs/msg/AnchorMapPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationCommandPubSubTypes.h>
#include <uwb_msgs/msg/CalibrationStatusPubSubTypes.h>
#include <uwb_msgs/msg/RangeArrayPubSubTypes.h>

#include "uwb/dds/participant.hpp"
#include "uwb/dds/reader.hpp"
#include "uwb/dds/stamp.hpp"
#include "uwb/dds/topics.hpp"
#include "uwb/dds/writer.hpp"

namespace uwb::test {

struct CalibratorHarness {
  // `name`: the test's participant name; `network`: the frame_id of the commands it sends.
  CalibratorHarness(int domain, const std::string& name, std::string network)
      : network(std::move(network)),
        participant(options(domain, name)),
        rounds(participant, dds::kRanges),
        commands(participant, dds::kCalibrationCommand),
        maps(participant, dds::kAnchors,
             [this](const uwb_msgs::msg::AnchorMap& m) {
               std::lock_guard<std::mutex> l(mutex);
               map_log.push_back(m);
             }),
        statuses(participant, dds::kCalibrationStatusLog, [this](const uwb_msgs::msg::CalibrationStatus& s) {
          std::lock_guard<std::mutex> l(mutex);
          status_log.push_back(s);
        }) {}

  std::vector<uwb_msgs::msg::AnchorMap> map_snapshot() {
    std::lock_guard<std::mutex> l(mutex);
    return map_log;
  }
  std::vector<uwb_msgs::msg::CalibrationStatus> status_snapshot() {
    std::lock_guard<std::mutex> l(mutex);
    return status_log;
  }
  size_t map_count() {
    std::lock_guard<std::mutex> l(mutex);
    return map_log.size();
  }
  uwb_msgs::msg::AnchorMap last_map() {
    std::lock_guard<std::mutex> l(mutex);
    return map_log.back();
  }
  size_t status_count() {
    std::lock_guard<std::mutex> l(mutex);
    return status_log.size();
  }
  // The first status from index `from` on in state `state` (DONE or FAILED ...) for `request`.
  std::optional<uwb_msgs::msg::CalibrationStatus> status_after(size_t from, uint32_t request, uint8_t state) {
    std::lock_guard<std::mutex> l(mutex);
    for (size_t i = from; i < status_log.size(); ++i)
      if (status_log[i].request_id() == request && status_log[i].state() == state) return status_log[i];
    return std::nullopt;
  }
  bool has_status(uint32_t request, uint8_t state) { return status_after(0, request, state).has_value(); }

  void command(uint8_t code, uint32_t request, uint16_t mpp = 0) {
    uwb_msgs::msg::CalibrationCommand c;
    c.header(dds::make_header(network));
    c.command(code);
    c.request_id(request);
    c.measurements_per_pair(mpp);
    commands.publish(c);
  }
  void start(uint32_t request) { command(uwb_msgs::msg::CalibrationCommand_Constants::START, request); }

  // Every endpoint matched with the calibrator's.
  bool connected() {
    return rounds.matched_readers() > 0 && commands.matched_readers() > 0 && maps.matched_writers() > 0 &&
           statuses.matched_writers() > 0;
  }

  static dds::ParticipantOptions options(int domain, const std::string& name) {
    dds::ParticipantOptions o;
    o.domain_id = domain;
    o.name = name;
    return o;
  }

  std::string network;
  std::mutex mutex;
  std::vector<uwb_msgs::msg::AnchorMap> map_log;
  std::vector<uwb_msgs::msg::CalibrationStatus> status_log;
  dds::Participant participant;
  dds::Writer<uwb_msgs::msg::RangeArrayPubSubType> rounds;
  dds::Writer<uwb_msgs::msg::CalibrationCommandPubSubType> commands;
  dds::Reader<uwb_msgs::msg::AnchorMapPubSubType> maps;
  dds::Reader<uwb_msgs::msg::CalibrationStatusPubSubType> statuses;
};

}  // namespace uwb::test
