// Anchor self-calibration from inter-anchor ranges.
#pragma once

#include "uwb/calibration/types.hpp"

#include <memory>
#include <vector>

namespace uwb::calibration {

// Keeps its working memory between calls, so recalibrating every few steps allocates little.
// Not thread-safe: use one Calibrator per thread.
class Calibrator {
 public:
  explicit Calibrator(Options options = {});
  ~Calibrator();
  Calibrator(Calibrator&&) noexcept;
  Calibrator& operator=(Calibrator&&) noexcept;
  Calibrator(const Calibrator&) = delete;
  Calibrator& operator=(const Calibrator&) = delete;

  const Options& options() const;
  void set_options(const Options& options);

  // Solves one round. `previous` (optional) is the last map of these anchors (same frame): it
  // seeds the solve and decides the mirror image, so moving anchors never flip between calls.
  // `carried` (optional): devices' range offsets from earlier maps, the prior of this round's
  // (with estimate_bias). The round is first solved without them: a device whose offset there lies
  // beyond 4 sigma of its carried value (a step: re-powered, swapped) is solved without it and
  // named in Result::offset_steps. With offsets carried a round costs two solves.
  // Never throws on bad input: the Result then says why it refused.
  Result calibrate(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                   const std::vector<AnchorPosition>* previous = nullptr,
                   const std::vector<CarriedOffset>* carried = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// How a map's device offsets become the next round's prior: their variance grows by a random walk
// over the time since the map, and never falls below floor_m^2, since a round's offsets err by its
// pairs' systematic errors, which robots standing still see again in every round: rounds of one
// geometry must not shrink them as if they were independent.
struct OffsetCarry {
  double walk_m_per_sqrt_s = 0.0005;  // antenna delays drift slowly: 3 cm per hour
  double floor_m = 0.02;
};

// The offsets of `map` that were estimated (variance > 0), carried over dt_s.
std::vector<CarriedOffset> carry_offsets(const std::vector<AnchorEstimate>& map, double dt_s,
                                         const OffsetCarry& carry = {});
// Offsets already in that form (e.g. MapRefiner::carried_offsets), carried over dt_s.
std::vector<CarriedOffset> carry_offsets(std::vector<CarriedOffset> offsets, double dt_s,
                                         const OffsetCarry& carry = {});

// One-shot convenience wrapper.
Result calibrate(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                 const Options& options = {}, const std::vector<AnchorPosition>* previous = nullptr);

}  // namespace uwb::calibration
