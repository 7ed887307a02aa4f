// The taped-map matrix on the LIAS fast run, in process: for each seed (a tape survey: every anchor
// 0.2 m off in a random direction) and each dimension, the localizer on the taped map alone and
// with the calibrator's refinement, and how the tags fare in the survey's frame (what a user
// sees), per third of the run, and with the frame removed. Prints one line per run.
//   lias_taped_matrix [first_seed] [last_seed] [tape_m] [trial|no-trial]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "replay.hpp"
#include "rigid_alignment.hpp"
#include "taped_map_session.hpp"

namespace uwb::real_data {
namespace {

ReplayConfig node_config(int dims) {
  ReplayConfig c;
  c.options.dimensions = dims;
  c.options.tag_height = 0.971;
  c.options.height_prior_sigma_m = dims == 3 ? 0.3 : 0.0;
  c.options.systematic_sigma_m = 0.07;
  c.options.refuse_ambiguous = false;
  c.options.outliers_long_only = true;
  c.options.outlier_false_alarm = 0.01;
  c.offset = TagOffset::kTracked;
  c.learn_anchor_offsets = true;
  return c;
}

struct Line {
  double third[3] = {0, 0, 0};
  int n[3] = {0, 0, 0};
  double mean = 0, frame_removed = 0, shape = 0;
  int fixes = 0, covered = 0, maps = 0;
};

Line run_one(const Run& run, unsigned seed, int dims, bool refine, bool trial, double tape_m) {
  const auto taped = taped_map(run, tape_m, tape_m * 1.5, seed);
  calibration::RefinerOptions ro = lias_refiner_options();
  ro.tag_dimensions = dims;
  TapedMapSession session(taped, ro, refine ? 5.0 : 1e9, trial);
  ReplayConfig config = node_config(dims);
  config.map_for = session.hook();
  const test::Rigid2d into_survey = survey_frame(run, taped);
  std::vector<Eigen::Vector2d> fixes(run.updates.size(), Eigen::Vector2d::Constant(NAN));
  Line l;
  config.on_fix = [&](std::size_t i, const TagUpdate& u, const localization::Fix& f) {
    if (!f.ok) return;
    const Eigen::Vector2d e = f.position.head<2>() - into_survey.apply(u.truth.head<2>());
    const int t = static_cast<int>(3 * i / run.updates.size());
    l.third[t] += e.norm();
    ++l.n[t];
    l.mean += e.norm();
    ++l.fixes;
    bool in = true;
    for (int k = 0; k < 2; ++k) in = in && std::fabs(e[k]) <= 3.0 * std::sqrt(f.covariance(k, k));
    l.covered += in;
    fixes[i] = f.position.head<2>();
  };
  replay(run, config);
  std::vector<Eigen::Vector2d> m, t;
  for (const auto& a : session.map()) {
    m.push_back(a.position.head<2>());
    t.push_back(run.anchors.at(a.id).head<2>());
  }
  const test::Rigid2d onto_truth = test::rigid_alignment_2d(m, t);
  for (std::size_t i = 0; i < fixes.size(); ++i)
    if (fixes[i].allFinite()) l.frame_removed += (onto_truth.apply(fixes[i]) - run.updates[i].truth.head<2>()).norm();
  for (int k = 0; k < 3; ++k) l.third[k] /= std::max(1, l.n[k]);
  l.mean /= std::max(1, l.fixes);
  l.frame_removed /= std::max(1, l.fixes);
  l.shape = aligned_anchor_error(run, session.map());
  l.maps = session.maps_published();
  return l;
}

}  // namespace
}  // namespace uwb::real_data

int main(int argc, char** argv) {
  using namespace uwb::real_data;
  const unsigned first = argc > 1 ? static_cast<unsigned>(std::atoi(argv[1])) : 1;
  const unsigned last = argc > 2 ? static_cast<unsigned>(std::atoi(argv[2])) : 20;
  const double tape = argc > 3 ? std::atof(argv[3]) : 0.2;
  const bool trial = !(argc > 4 && std::string(argv[4]) == "no-trial");
  const Run run = load_run(std::string(UWB_REAL_DATA_DIR) + "/lias_dynamic_fast");
  double worst_third = -1, worst_removed = 0, sum_off = 0, sum_ref = 0;
  int runs = 0;
  for (int dims : {2, 3})
    for (unsigned seed = first; seed <= last; ++seed) {
      const Line off = run_one(run, seed, dims, false, trial, tape);
      const Line ref = run_one(run, seed, dims, true, trial, tape);
      double worst = -1;
      for (int k = 0; k < 3; ++k) worst = std::max(worst, ref.third[k] - off.third[k]);
      worst_third = std::max(worst_third, worst);
      worst_removed = std::max(worst_removed, ref.frame_removed);
      sum_off += off.mean;
      sum_ref += ref.mean;
      ++runs;
      std::printf("%dD seed %2u: off %.4f (%.3f %.3f %.3f) | refined %.4f (%.3f %.3f %.3f) frame-removed %.4f "
                  "shape %.3f cover %.3f maps %d fixed %d/%zu | worst third %+.4f\n",
                  dims, seed, off.mean, off.third[0], off.third[1], off.third[2], ref.mean, ref.third[0], ref.third[1],
                  ref.third[2], ref.frame_removed, ref.shape, static_cast<double>(ref.covered) / ref.fixes, ref.maps,
                  ref.fixes, run.updates.size(), worst);
    }
  std::printf("runs %d: mean off %.4f refined %.4f; worst third refined - off %+.4f; worst frame-removed %.4f\n", runs,
              sum_off / runs, sum_ref / runs, worst_third, worst_removed);
  return 0;
}
