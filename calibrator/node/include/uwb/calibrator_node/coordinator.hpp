// The calibrator's protocol, free of DDS and of clocks: what START, ABORT, a round, a solved round
// and the passing time do. Like the bridge's sessions, each call takes the time (`now`) and
// returns the actions for the node to carry out: statuses to publish in order, a START to send,
// a round to solve. The node only converts messages and carries actions out.
//
//   Idle --START--> Measuring --round--> Solving --solved--> Idle
//                   Measuring --timeout / ABORT / a newer START (superseded)--> Idle / Measuring
//                   Solving --START--> Measuring (the round being solved still ends DONE/FAILED)
//
// - A START is taken once per request_id (the last 32 are remembered; uwb_ctl repeats it until it
//   is answered). A periodic START (request 0: the period, the odometry trigger) joins a round
//   being measured; it never supersedes an operator's request.
// - A round is taken unless it is stamped at or before the last round taken (out of order or
//   repeated), except when that last stamp lies far ahead of the wall clock (the clock was set back).
// - Periodic rounds: every period_s once the START readers have settled (a START written before
//   the bridges' readers matched is lost: the topic is volatile), or after 2 periods regardless.
// Not thread-safe: the node serialises calls.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "uwb/calibrator_node/origin_device_watch.hpp"
#include "uwb/dds/diagnostic.hpp"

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

struct CoordinatorOptions {
  double period_s = 0.0;                   // calibrator.period_s; 0: no periodic rounds
  double round_timeout_s = 10.0;           // calibrator.round_timeout_s
  uint16_t measurements_per_pair = 5;      // calibrator.measurements_per_pair (a START's 0)
  double odometry_min_interval_s = 0.0;    // calibrator.odometry.min_interval_s
  std::size_t anchors = 0;                 // for the expected length of a round (progress)
};

class Coordinator {
 public:
  using Clock = std::chrono::steady_clock;
  enum class Phase { Idle, Measuring, Solving };
  enum class State : uint8_t { Idle = 0, Measuring = 1, Solving = 2, Done = 3, Failed = 4 };  // CalibrationStatus
  struct Status {
    uint32_t request_id = 0;
    State state = State::Idle;
    float progress = 0.0f;
    std::string message;
  };
  struct Actions {
    std::vector<Status> statuses;   // to publish, in this order
    bool send_start = false;        // write a START with request_id 0 (periodic or odometry)
    std::optional<uint32_t> solve;  // on_round: solve the round, for this request (0: unrequested)
  };

  // `now`: when the node starts. With no map yet the first periodic round comes a second later
  // (discovery), not a whole period; a map restored from the state file waits a whole period.
  Coordinator(const CoordinatorOptions& options, Clock::time_point now);
  void map_restored(uint32_t calibration_id, Clock::time_point now);

  Actions on_start(uint32_t request_id, uint16_t measurements_per_pair, Clock::time_point now);
  Actions on_abort(uint32_t request_id);
  Actions on_unknown_command(uint8_t code, uint32_t request_id);
  // Round number `round`, stamped `stamp_s` (0: unstamped), arrived; wall_now_s: the wall clock now.
  Actions on_round(uint32_t round, double stamp_s, double wall_now_s);
  // The round handed out by on_round was solved (ok) or not; `message` is DONE's note or the
  // reason of FAILED. The node publishes the map before it carries out these actions.
  Actions on_solved(uint32_t request_id, bool ok, const std::string& message, Clock::time_point now);
  // Every ~100 ms. command_readers: readers of CalibrationCommand matched now (ours included);
  // odometry_due: why the propagated map wants a round, or empty.
  Actions on_tick(Clock::time_point now, int command_readers, const std::string& odometry_due);
  // A status of another node's /diagnostics (the origin anchor's bridge: why a round never came).
  void on_diagnostic(const dds::Diagnostic& status, Clock::time_point now) { origin_.on_status(status, now); }

  Phase phase() const { return phase_; }
  const char* phase_name() const;
  Stats& stats() { return stats_; }
  const Stats& stats() const { return stats_; }

 private:
  bool already_taken(uint32_t request_id);
  void start(uint32_t request_id, uint16_t measurements_per_pair, Clock::time_point now, Actions& out);
  void measuring_tick(Clock::time_point now, Actions& out);
  bool commands_settled(Clock::time_point now, int command_readers);
  double expected_round_s(uint16_t measurements_per_pair) const;
  double since_last_round_s(Clock::time_point now) const;

  const CoordinatorOptions options_;
  Phase phase_ = Phase::Idle;
  uint32_t request_id_ = 0;
  unsigned solving_ = 0;  // rounds handed out by on_round() and not solved yet
  uint16_t measurements_per_pair_ = 0;
  Clock::time_point measuring_since_{};
  Clock::time_point last_progress_{};
  Clock::time_point last_round_{};
  int command_readers_ = 0;
  Clock::time_point command_readers_since_{};
  double last_round_stamp_s_ = 0.0;  // header stamp of the last round taken (0: none yet)
  std::vector<uint32_t> taken_requests_;
  OriginDeviceWatch origin_;
  Stats stats_;
};

}  // namespace uwb::calibrator_node
