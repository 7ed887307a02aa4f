// One cell of the taped-map matrix on a recorded run: the localizer (as the node runs the library)
// on a tape survey of the anchors (every anchor `tape_m` off in a seeded random direction, sigma
// 1.5 x that), with or without the calibrator's refinement from the tags' traffic, scored in the
// survey's frame (what a user sees: no range can see the tape's own rigid error) per third of
// the run, and with the frame removed (the fixes moved by the best rigid motion of the final map's
// anchors onto the surveyed ones).
#pragma once

#include "real_data.hpp"

namespace uwb::real_data {

struct TapedCase {
  unsigned seed = 1;
  int dimensions = 3;      // the localizer's (and the refiner's tags'); anchors are refined in 2-D
  bool refine = true;      // refine_period_s 5 s; false: the taped map alone
  bool trial = true;       // refined maps go out once they passed their MapTrial
  double tape_m = 0.2;
};

struct TapedScore {
  double third[3] = {0.0, 0.0, 0.0};  // survey frame: mean horizontal error per third of the run
  double mean_m = 0.0;                // ... over the run
  double frame_removed_m = 0.0;
  double shape_before_m = 0.0, shape_after_m = 0.0;  // the map's anchors after the best rigid alignment
  double covered = 0.0;               // share of fixes with x and y within 3 sigma
  int fixes = 0, updates = 0, maps = 0;
  // Each published map against the one before it, on the 5 s of updates after it went out: every
  // update fixed on both (as plain geometry: a fresh localizer, the tag's offset free), scored in
  // the survey's frame. The largest excess of a new map's mean error over its predecessor's.
  double worst_map_step_m = 0.0;
  int maps_worse = 0;  // published maps with a positive excess
};

TapedScore run_taped_case(const Run& run, const TapedCase& c);

}  // namespace uwb::real_data
