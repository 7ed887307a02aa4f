#include "uwb/calibrator_node/coordinator.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "uwb/dds/wall_clock.hpp"

namespace uwb::calibrator_node {

namespace {

using Clock = Coordinator::Clock;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

Coordinator::Coordinator(const CoordinatorOptions& options, Clock::time_point now)
    : options_(options), last_round_(now), command_readers_since_(now) {
  if (options_.period_s > 0) last_round_ = now - seconds(options_.period_s - 1.0);
}

void Coordinator::map_restored(uint32_t calibration_id, Clock::time_point now) {
  stats_.calibration_id = calibration_id;
  last_round_ = now;
}

const char* Coordinator::phase_name() const {
  switch (phase_) {
    case Phase::Idle: return "idle";
    case Phase::Measuring: return "measuring";
    case Phase::Solving: return "solving";
  }
  return "?";
}

Coordinator::Actions Coordinator::on_start(uint32_t request_id, uint16_t measurements_per_pair, Clock::time_point now) {
  ++stats_.commands;
  if (already_taken(request_id)) return {};
  // A periodic START (request 0: ours, or the odometry trigger) joins the round being measured;
  // it never supersedes an operator's request.
  if (request_id == 0 && phase_ != Phase::Idle) return {};
  const uint16_t mpp = measurements_per_pair != 0 ? measurements_per_pair : options_.measurements_per_pair;
  Actions out;
  if (phase_ == Phase::Measuring && request_id_ != request_id) {
    out.statuses.push_back({request_id_, State::Failed, 0.0f, fmt::format("superseded by request {}", request_id)});
    ++stats_.failures;
  }
  start(request_id, mpp, now, out);
  return out;
}

void Coordinator::start(uint32_t request_id, uint16_t mpp, Clock::time_point now, Actions& out) {
  phase_ = Phase::Measuring;
  request_id_ = request_id;
  measurements_per_pair_ = mpp;
  measuring_since_ = now;
  last_progress_ = now;
  last_round_ = now;  // a period starts again from a request
  spdlog::info("request {}: measuring ({} measurements per pair)", request_id, mpp);
  out.statuses.push_back({request_id, State::Measuring, 0.0f, ""});
}

bool Coordinator::already_taken(uint32_t request_id) {
  constexpr std::size_t kRemembered = 32;
  if (request_id == 0) return false;  // the periodic rounds
  if (std::find(taken_requests_.begin(), taken_requests_.end(), request_id) != taken_requests_.end()) {
    ++stats_.repeated_starts;
    return true;
  }
  if (taken_requests_.size() == kRemembered) taken_requests_.erase(taken_requests_.begin());
  taken_requests_.push_back(request_id);
  return false;
}

Coordinator::Actions Coordinator::on_abort(uint32_t request_id) {
  ++stats_.commands;
  if (phase_ != Phase::Measuring) return {};
  phase_ = Phase::Idle;
  spdlog::info("request {} aborted", request_id_);
  return {{{request_id_, State::Idle, 0.0f, fmt::format("aborted by request {}", request_id)}}, false, std::nullopt};
}

Coordinator::Actions Coordinator::on_unknown_command(uint8_t code, uint32_t request_id) {
  ++stats_.commands;
  ++stats_.unknown_commands;
  ++stats_.failures;
  spdlog::warn("refused command code {} (request {}): only START (0) and ABORT (1) exist", code, request_id);
  return {{{request_id, State::Failed, 0.0f, fmt::format("unknown command code {} (expected START=0 or ABORT=1)", code)}},
          false, std::nullopt};
}

Coordinator::Actions Coordinator::on_round(uint32_t round, double stamp_s, double wall_now_s) {
  ++stats_.rounds;
  // Out of order or repeated: a round not after the last one taken would publish an older map as
  // the newest. A last stamp far ahead of the clock means the clock was stepped back: take it.
  if (stamp_s > 0.0 && stamp_s <= last_round_stamp_s_ && !dds::clock_set_back(last_round_stamp_s_, wall_now_s)) {
    ++stats_.stale_rounds;
    spdlog::warn("round {} dropped: stamped {:.3f}, not after the last round taken ({:.3f}): out of order or "
                 "repeated", round, stamp_s, last_round_stamp_s_);
    return {};
  }
  if (stamp_s > 0.0) last_round_stamp_s_ = stamp_s;
  const uint32_t request_id = phase_ == Phase::Measuring ? request_id_ : 0;
  phase_ = Phase::Solving;
  ++solving_;
  return {{{request_id, State::Solving, 0.9f, ""}}, false, request_id};
}

Coordinator::Actions Coordinator::on_solved(uint32_t request_id, bool ok, const std::string& message,
                                            Clock::time_point now) {
  last_round_ = now;
  if (solving_ > 0) --solving_;
  // A START taken while this round was being solved is being measured now: it stays so, to get
  // its own round (and DONE or FAILED), not the next periodic one's request 0.
  if (phase_ == Phase::Solving) phase_ = solving_ > 0 ? Phase::Solving : Phase::Idle;
  if (!ok) {
    ++stats_.failures;
    return {{{request_id, State::Failed, 0.0f, message}}, false, std::nullopt};
  }
  ++stats_.maps;
  return {{{request_id, State::Done, 1.0f, message}}, false, std::nullopt};
}

Coordinator::Actions Coordinator::on_tick(Clock::time_point now, int command_readers, const std::string& odometry_due) {
  Actions out;
  const bool settled = commands_settled(now, command_readers);
  const double period = options_.period_s;
  if (phase_ == Phase::Measuring) {
    measuring_tick(now, out);
  } else if (phase_ == Phase::Idle && period > 0 && since_last_round_s(now) >= period &&
             (settled || since_last_round_s(now) >= 2 * period)) {
    last_round_ = now;
    out.send_start = true;
  }
  if (!odometry_due.empty() && phase_ == Phase::Idle && !out.send_start &&
      since_last_round_s(now) >= options_.odometry_min_interval_s) {
    last_round_ = now;
    ++stats_.odometry_triggers;
    spdlog::info("{}: requesting a round", odometry_due);
    out.send_start = true;
  }
  return out;
}

// The request being measured: FAILED when no round came within the timeout (with what the origin
// anchor's bridge says of its device), else its progress every 200 ms.
void Coordinator::measuring_tick(Clock::time_point now, Actions& out) {
  const double elapsed = std::chrono::duration<double>(now - measuring_since_).count();
  if (elapsed > options_.round_timeout_s) {
    phase_ = Phase::Idle;
    ++stats_.timeouts;
    ++stats_.failures;
    const std::string why = fmt::format("no ranges within {:g} s: {}", options_.round_timeout_s, origin_.cause(now));
    spdlog::warn("request {}: {}", request_id_, why);
    out.statuses.push_back({request_id_, State::Failed, 0.0f, why});
  } else if (now - last_progress_ >= std::chrono::milliseconds(200)) {
    last_progress_ = now;
    const double progress = std::min(0.85, 0.85 * elapsed / expected_round_s(measurements_per_pair_));
    out.statuses.push_back({request_id_, State::Measuring, static_cast<float>(progress), ""});
  }
}

// A START reaches every command reader matched when it is written, no later one: wait until some
// reader besides our own is matched and their number has held for a second (participants still
// discovering or authenticating, DDS Security's handshakes above all, change it).
bool Coordinator::commands_settled(Clock::time_point now, int command_readers) {
  if (command_readers != command_readers_) {
    command_readers_ = command_readers;
    command_readers_since_ = now;
  }
  return command_readers >= 2 && now - command_readers_since_ >= std::chrono::seconds(1);
}

double Coordinator::expected_round_s(uint16_t mpp) const {
  // The TIERS firmware: every ordered pair waits out a receive timeout (~65 ms) plus its exchanges.
  const double n = static_cast<double>(options_.anchors);
  return 0.2 + n * (n - 1.0) * (0.065 + 0.004 * mpp);
}

double Coordinator::since_last_round_s(Clock::time_point now) const {
  return std::chrono::duration<double>(now - last_round_).count();
}

}  // namespace uwb::calibrator_node
