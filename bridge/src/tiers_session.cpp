#include "uwb/bridge/tiers_session.hpp"

#include <cmath>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace uwb::bridge {

namespace {

std::size_t checked_count(const TiersSession::Config& c) {
  const auto& ids = c.anchor_ids;
  if (ids.empty()) throw std::invalid_argument("tiers-autocal session: the deployment lists no anchors");
  if (ids.size() > TiersParser::kMaxAnchors) {
    throw std::invalid_argument("tiers-autocal session: " + std::to_string(ids.size()) +
                                " anchors, at most " + std::to_string(TiersParser::kMaxAnchors));
  }
  std::vector<uint16_t> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
  if (dup != sorted.end()) {
    throw std::invalid_argument("tiers-autocal session: anchor id " + std::to_string(*dup) + " is listed twice");
  }
  if (c.round_timeout <= Duration::zero()) {
    throw std::invalid_argument("tiers-autocal session: round timeout must be positive");
  }
  return ids.size();
}

std::string seconds_text(Duration d) {
  const double s = std::chrono::duration<double>(d).count();
  std::string t = std::to_string(s);
  t.erase(t.find_last_not_of('0') + 1);
  if (!t.empty() && t.back() == '.') t.pop_back();
  return t + " s";
}

}  // namespace

TiersSession::TiersSession(Config config) : config_(std::move(config)), parser_(checked_count(config_)) {}

void TiersSession::on_open(TimePoint now) {
  set_connected(true);
  parser_.reset();
  waiting_ = false;
  set_detail("");
  if (held_until_) {
    held_until_.reset();
    send_start(now);
  }
}

void TiersSession::on_close(TimePoint now) {
  if (waiting_) fail(now, "device disconnected during the round");
  set_connected(false);
  parser_.reset();
}

void TiersSession::on_bytes(const uint8_t* data, std::size_t size, TimePoint now) {
  const uint64_t dropped_before = parser_.stats().frames_dropped;
  for (const TiersRound& round : parser_.feed(data, size)) deliver(round, now);
  if (parser_.stats().frames_dropped != dropped_before) {
    set_detail("dropped a garbled matrix (" + std::to_string(parser_.stats().frames_dropped) + " so far)");
  }
}

void TiersSession::on_tick(TimePoint now) {
  if (waiting_ && now >= deadline_) fail(now, "no matrix within " + seconds_text(config_.round_timeout));
  if (held_until_ && now >= *held_until_) {
    held_until_.reset();
    fail(now, "START not written: the device stayed disconnected for " + seconds_text(config_.round_timeout));
  }
}

std::optional<TimePoint> TiersSession::next_deadline() const {
  if (waiting_) return deadline_;
  return held_until_;
}

StartResult TiersSession::start_round(TimePoint now) {
  if (waiting_ || held_until_) return StartResult::Busy;
  if (!connected()) {
    held_until_ = now + config_.round_timeout;
    return StartResult::Held;
  }
  send_start(now);
  return StartResult::Started;
}

void TiersSession::send_start(TimePoint now) {
  write("S");
  waiting_ = true;
  deadline_ = now + config_.round_timeout;
  set_detail("");
}

bool TiersSession::abort_round(TimePoint now) {
  if (held_until_) {
    held_until_.reset();
    fail(now, "aborted before the device was back");
    return true;
  }
  if (!waiting_) return false;
  fail(now, "aborted");
  return true;
}

DeviceState TiersSession::state() const { return waiting_ ? DeviceState::WaitingForRound : DeviceState::Idle; }

double sample_sd_factor(uint16_t samples) {
  return samples > 1 ? std::sqrt(static_cast<double>(samples) / (samples - 1.0)) : 1.0;
}

void TiersSession::deliver(const TiersRound& round, TimePoint now) {
  RangeBatch batch;
  batch.stamp = now;
  batch.requested = waiting_;
  if (++round_id_ == 0) round_id_ = 1;  // 0 means "streamed" on the wire
  batch.round = round_id_;
  ++rounds_;
  const auto& ids = config_.anchor_ids;
  for (std::size_t i = 0; i < round.n; ++i) {
    for (std::size_t j = 0; j < round.n; ++j) {
      const auto& cell = round.at(i, j);
      if (i == j || !cell) continue;
      // The firmware reports the population SD of its samples; Range.stddev carries the sample SD.
      const double sd_m = cell->sd_cm ? *cell->sd_cm / 100.0 * sample_sd_factor(config_.samples_per_pair) : 0.0;
      if (auto r = make_range(config_.correction, ids[i], ids[j], RangeKind::AnchorAnchor,
                              cell->distance_cm / 100.0, sd_m, config_.samples_per_pair, 0)) {
        batch.ranges.push_back(*r);
      }
    }
  }
  waiting_ = false;
  set_detail(batch.ranges.empty() ? "the round measured no pair" : "");
  emit(std::move(batch));
}

void TiersSession::fail(TimePoint now, std::string reason) {
  waiting_ = false;
  set_detail("last round: " + reason);
  emit(RoundFailure{now, std::move(reason)});
}

}  // namespace uwb::bridge
