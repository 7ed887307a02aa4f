// Session for a tiers-autocal device (the TIERS autocalibration firmware, N anchors).
// start_round() writes `S`; the matrix that follows becomes one RangeBatch with round != 0 and an
// anchor-anchor Range for every measured pair i → j (i != j; both directions when both are there),
// matrix index i being anchor_ids[i]. No matrix within round_timeout → RoundFailure.
// abort_round() only stops the waiting: the firmware cannot be interrupted, so a matrix that still
// arrives is delivered with requested = false (as is any matrix nobody asked this session for,
// e.g. after a timeout); the node decides whether to publish those.
// A START while the device is not connected (unplugged, reopening) is held for round_timeout and
// written as soon as the device is back; held longer, it ends in a RoundFailure that says why.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "uwb/bridge/device_kind.hpp"
#include "uwb/bridge/session.hpp"
#include "uwb/bridge/tiers_parser.hpp"

namespace uwb::bridge {

// sqrt(n / (n - 1)): the firmware's population SD of n samples to the sample SD (1 for n <= 1).
double sample_sd_factor(uint16_t samples);

class TiersSession final : public Session {
 public:
  struct Config {
    std::vector<uint16_t> anchor_ids;  // the deployment's `anchors`, in order (matrix index i)
    RangeCorrection correction;        // of this device's entry
    uint16_t samples_per_pair = 5;     // Range.samples: the firmware's MAX_ITER
    Duration round_timeout = std::chrono::seconds(10);
  };

  // std::invalid_argument when anchor_ids is empty, too long or has duplicates, or the timeout
  // is not positive.
  explicit TiersSession(Config config);

  Protocol protocol() const override { return Protocol::TiersAutocal; }
  void on_open(TimePoint now) override;
  void on_close(TimePoint now) override;
  void on_bytes(const uint8_t* data, std::size_t size, TimePoint now) override;
  void on_tick(TimePoint now) override;
  std::optional<TimePoint> next_deadline() const override;
  StartResult start_round(TimePoint now) override;
  bool abort_round(TimePoint now) override;
  DeviceState state() const override;
  const ParserStats& parser_stats() const override { return parser_.stats(); }

  uint32_t rounds_delivered() const { return rounds_; }

 private:
  void deliver(const TiersRound& round, TimePoint now);
  void fail(TimePoint now, std::string reason);
  void send_start(TimePoint now);

  Config config_;
  TiersParser parser_;
  bool waiting_ = false;
  TimePoint deadline_{};
  std::optional<TimePoint> held_until_;  // a START waiting for the device to come back
  uint32_t rounds_ = 0;
  uint32_t round_id_ = 0;
};

}  // namespace uwb::bridge
