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
  // (with estimate_bias); a device whose carried offset the round contradicts beyond 4 sigma
  // (a step: re-powered, swapped) is solved without it and named in Result::offset_steps.
  // Never throws on bad input: the Result then says why it refused.
  Result calibrate(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                   const std::vector<AnchorPosition>* previous = nullptr,
                   const std::vector<CarriedOffset>* carried = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot convenience wrapper.
Result calibrate(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                 const Options& options = {}, const std::vector<AnchorPosition>* previous = nullptr);

}  // namespace uwb::calibration
