// Whether a refined map helps the tags, judged on tag updates it was not fitted to.
//
// A refinement fits its map to the updates it has seen, so its own residuals always favour it. The
// trial holds a candidate back and fixes each of the next updates twice: on the candidate and on
// the map in use. The ranges are solved against each map as plain geometry (anchor positions and
// offsets taken as exact, the tag's own offset free), so that a map which states a larger
// uncertainty does not win by excusing its residuals. After `updates` of them the candidate
// passes when the ranges fit it no worse on average (mean squared range residual, metres^2).
//
// A rigid motion of the whole map changes no range, so no tag update can see one. The step from
// the map in use is therefore also checked against the two maps' covariances: an anchor that moves
// beyond `step_sigmas` of their combined SD holds the candidate back (a refinement that jumped).
// DDS-free; not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "uwb/calibration/map_refiner.hpp"
#include "uwb/localization/localizer.hpp"

namespace uwb::calibration {

struct TrialOptions {
  std::size_t updates = 30;  // held-out updates that decide a trial (~1 s of 3 tags at 10 Hz)
  double step_sigmas = 4.0;  // an anchor's step beyond this many combined SDs holds the candidate back
  double tolerance = 0.0;    // the candidate may fit up to this share worse (0: no worse at all)
};

// How the refiner and the trial solve a tag update: its tag dimensions, height and height prior,
// and the range model's systematic error.
localization::Options tag_fix_options(const RefinerOptions& options);

class MapTrial {
 public:
  enum class Verdict { kNone, kPending, kPassed, kFailed };

  // `fix_options`: how a tag update is solved (the refiner's tag dimensions and height prior).
  MapTrial(const localization::Options& fix_options, const TrialOptions& options = {});

  // Starts the trial of `candidate` against `in_use` (same anchors, same order). A trial under way
  // is replaced: the newer candidate holds what the older one knew. Fails at once when the step
  // is inconsistent with the covariances (verdict() kFailed, reason() says which anchor).
  void propose(const std::vector<AnchorEstimate>& candidate, const std::vector<AnchorEstimate>& in_use);
  // A tag update that arrived after the proposal. Returns kPassed or kFailed on the update that
  // decides the trial (which then ends: candidate() stays readable until the next proposal),
  // kPending before, kNone when no trial is under way.
  Verdict add(const TagUpdate& update);

  // Ends a trial under way without a verdict (a round's map superseded the candidate).
  void clear() { verdict_ = Verdict::kNone; }

  Verdict verdict() const { return verdict_; }
  const std::vector<AnchorEstimate>& candidate() const { return candidate_; }
  // Why it failed, or what it measured when it passed.
  const std::string& reason() const { return reason_; }

 private:
  bool fit(const std::vector<AnchorEstimate>& map, const TagUpdate& update, double& squared_residual) const;
  void decide();

  localization::Localizer localizer_;
  TrialOptions options_;
  std::vector<AnchorEstimate> candidate_, in_use_;
  Verdict verdict_ = Verdict::kNone;
  std::size_t seen_ = 0;
  double candidate_sum_ = 0.0, in_use_sum_ = 0.0;
  std::string reason_;
};

}  // namespace uwb::calibration
