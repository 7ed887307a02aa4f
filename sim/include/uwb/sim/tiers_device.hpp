// An emulated DWM1001 running the TIERS autocalibration firmware, generalised to N anchors.
// The initiator (the first anchor of the deployment) waits for the byte 'S', runs a round over
// every anchor of the world taking as long as the firmware would, prints the handovers and the
// N x N matrix, then waits again. Other anchors only print the boot line.
#pragma once

#include <cstddef>
#include <deque>
#include <string>

#include "uwb/sim/emulated_device.hpp"
#include "uwb/sim/world.hpp"

namespace uwb::sim {

struct TiersTiming {
  int measurements_per_pair = 5;         // the firmware's MAX_ITER
  double pair_timeout_s = 0.065;         // each pair's finish broadcast waits out the rx timeout
  double measurement_interval_s = 0.0035;  // one SS-TWR exchange plus RNG_DELAY_MS
  // N (N-1) pairs; about 1 s for 4 anchors and 5 measurements, 60 s with 50 at 100 ms.
  double round_seconds(std::size_t anchors) const;
};

class TiersDevice : public EmulatedDevice {
 public:
  TiersDevice(ByteSink& out, World& world, bool initiator, TiersTiming timing);

  void boot(TimePoint now) override;
  void receive(std::string_view bytes, TimePoint now) override;
  void tick(TimePoint now) override;
  std::optional<TimePoint> next_deadline() const override;

  bool initiator() const { return initiator_; }
  bool round_in_progress() const { return !pending_.empty(); }
  std::size_t rounds_started() const { return rounds_; }

 private:
  struct Output {
    TimePoint at;
    std::string body;
    std::string terminator;
  };

  World& world_;
  bool initiator_;
  TiersTiming timing_;
  std::deque<Output> pending_;
  std::size_t rounds_ = 0;
};

}  // namespace uwb::sim
