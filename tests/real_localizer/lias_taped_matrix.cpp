// The taped-map matrix on the LIAS fast run, in process (taped_matrix.hpp): for each seed and
// each dimension, the taped map alone and refined from the tags' traffic. One line per run, then
// the summary the property test (lias_taped_map_test.cpp) asserts on.
//   lias_taped_matrix [first_seed] [last_seed] [tape_m] [trial|no-trial]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "taped_matrix.hpp"

int main(int argc, char** argv) {
  using namespace uwb::real_data;
  const unsigned first = argc > 1 ? static_cast<unsigned>(std::atoi(argv[1])) : 1;
  const unsigned last = argc > 2 ? static_cast<unsigned>(std::atoi(argv[2])) : 20;
  TapedCase c;
  c.tape_m = argc > 3 ? std::atof(argv[3]) : 0.2;
  c.trial = !(argc > 4 && std::string(argv[4]) == "no-trial");
  const Run run = load_run(std::string(UWB_REAL_DATA_DIR) + "/lias_dynamic_fast");
  double worst_third = -1.0, worst_removed = 0.0, sum_off = 0.0, sum_refined = 0.0, worst_step = 0.0;
  int runs = 0, maps = 0, maps_worse = 0;
  for (int dims : {2, 3})
    for (unsigned seed = first; seed <= last; ++seed) {
      c.seed = seed;
      c.dimensions = dims;
      c.refine = false;
      const TapedScore off = run_taped_case(run, c);
      c.refine = true;
      const TapedScore r = run_taped_case(run, c);
      double worst = -1.0;
      for (int k = 0; k < 3; ++k) worst = std::max(worst, r.third[k] - off.third[k]);
      worst_third = std::max(worst_third, worst);
      worst_removed = std::max(worst_removed, r.frame_removed_m);
      worst_step = std::max(worst_step, r.worst_map_step_m);
      maps += r.maps;
      maps_worse += r.maps_worse;
      sum_off += off.mean_m;
      sum_refined += r.mean_m;
      ++runs;
      std::printf("%dD seed %2u: off %.4f (%.3f %.3f %.3f) | refined %.4f (%.3f %.3f %.3f) frame removed %.4f, shape "
                  "%.3f -> %.3f, 3-sigma %.3f, %d maps (%d worse than the one before, by up to %.4f), fixed %d/%d | "
                  "worst third %+.4f\n",
                  dims, seed, off.mean_m, off.third[0], off.third[1], off.third[2], r.mean_m, r.third[0], r.third[1],
                  r.third[2], r.frame_removed_m, r.shape_before_m, r.shape_after_m, r.covered, r.maps, r.maps_worse,
                  r.worst_map_step_m, r.fixes, r.updates, worst);
    }
  std::printf("runs %d: mean off %.4f refined %.4f; worst third refined - off %+.4f; worst frame removed %.4f; %d maps "
              "published, %d worse than the one before on their next 5 s (worst by %.4f m)\n",
              runs, sum_off / runs, sum_refined / runs, worst_third, worst_removed, maps, maps_worse, worst_step);
  return 0;
}
