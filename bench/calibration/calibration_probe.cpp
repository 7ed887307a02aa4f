#include "calibration_probe.hpp"

#include <thread>

#include "uwb/dds/stamp.hpp"
#include "uwb/dds/topics.hpp"

namespace uwb::bench {

namespace msg = uwb_msgs::msg;
namespace st = msg::CalibrationStatus_Constants;

CalibrationProbe::CalibrationProbe(dds::Participant& participant, bool watch_ranges)
    : commands_(participant, dds::kCalibrationCommand),
      rounds_(participant, dds::kRanges),
      status_(participant, dds::kCalibrationStatusLog, [this](const msg::CalibrationStatus& s) { on_status(s); }),
      maps_(participant, dds::kAnchors, [this](const msg::AnchorMap& m) { on_map(m); }) {
  if (watch_ranges)
    ranges_ = std::make_unique<dds::Reader<msg::RangeArrayPubSubType>>(
        participant, dds::kRanges, [this](const msg::RangeArray& r) { on_ranges(r); });
}

bool CalibrationProbe::wait_matched(int command_readers, std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  auto matched = [&] {
    // Our own range reader (watching) matches our own writer: the bridge's writer is the second.
    const bool ranges = ranges_ ? ranges_->matched_writers() > 1 : rounds_.matched_readers() > 0;
    return commands_.matched_readers() >= command_readers && status_.matched_writers() > 0 &&
           maps_.matched_writers() > 0 && ranges;
  };
  while (Clock::now() < until && !matched()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return matched();
}

std::optional<RequestTiming> CalibrationProbe::request(uint32_t request_id, const msg::RangeArray* answer,
                                                       std::chrono::milliseconds timeout, std::string& why) {
  msg::CalibrationCommand c;
  c.header(dds::make_header("bench"));
  c.command(msg::CalibrationCommand_Constants::START);
  c.request_id(request_id);
  c.measurements_per_pair(0);
  std::unique_lock<std::mutex> lock(mutex_);
  request_id_ = request_id;
  answering_ = answer != nullptr;
  if (answer) {
    answer_ = *answer;
    answer_.round(request_id);
  }
  measuring_ = round_ = map_ = Clock::time_point{};
  failure_.clear();
  start_ = Clock::now();
  lock.unlock();
  if (!commands_.publish(c)) {
    why = "START not written";
    return std::nullopt;
  }
  lock.lock();
  const bool finished = done_.wait_for(lock, timeout, [&] { return map_ != Clock::time_point{} || !failure_.empty(); });
  request_id_ = 0;
  if (!finished) {
    why = "no AnchorMap within the timeout";
    return std::nullopt;
  }
  if (!failure_.empty()) {
    why = "FAILED: " + failure_;
    return std::nullopt;
  }
  auto us = [&](Clock::time_point t) {
    return t == Clock::time_point{} ? 0.0 : std::chrono::duration<double, std::micro>(t - start_).count();
  };
  return RequestTiming{us(measuring_), us(round_), us(map_)};
}

void CalibrationProbe::on_status(const msg::CalibrationStatus& s) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (request_id_ == 0 || s.request_id() != request_id_) return;
  if (s.state() == st::FAILED) {
    failure_ = s.message().empty() ? "no reason given" : s.message();
    lock.unlock();
    done_.notify_all();
    return;
  }
  if (s.state() != st::MEASURING || measuring_ != Clock::time_point{}) return;
  measuring_ = Clock::now();
  if (!answering_) return;
  answer_.header(dds::make_header("bench"));
  round_ = Clock::now();
  rounds_.publish(answer_);  // under the lock: the map cannot be noted before the round is
}

void CalibrationProbe::on_map(const msg::AnchorMap& m) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (request_id_ == 0 || m.request_id() != request_id_ || map_ != Clock::time_point{}) return;
  map_ = Clock::now();
  lock.unlock();
  done_.notify_all();
}

void CalibrationProbe::on_ranges(const msg::RangeArray& r) {
  std::lock_guard<std::mutex> lock(mutex_);
  // The bridge's round of our network ("bench"); tag ranges (round 0) and other networks are not it.
  if (request_id_ == 0 || answering_ || r.round() == 0 || r.header().frame_id() != "bench" ||
      round_ != Clock::time_point{})
    return;
  round_ = Clock::now();
}

}  // namespace uwb::bench
