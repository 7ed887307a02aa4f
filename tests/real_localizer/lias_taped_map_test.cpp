// The LIAS fast run of moving tags (tests/data/real/lias_dynamic_fast) on a taped map: every
// anchor 0.2 m off in a random direction, given as a survey (sigma 0.3 m, not fixed), no
// inter-anchor ranges. The calibrator's refiner learns the map from the tags' own ranges while the
// localizer fixes them (in process, as the nodes run). Scored in the survey's frame against the
// surveyed anchors and the motion-capture tags.
#include <gtest/gtest.h>

#include <cstdio>

#include "replay.hpp"
#include "rigid_alignment.hpp"
#include "taped_map_session.hpp"
#include "taped_matrix.hpp"

namespace uwb::real_data {
namespace {

constexpr double kTapeErrorM = 0.2;
constexpr double kTapeSigmaM = 0.3;
constexpr double kRefinePeriodS = 5.0;

// The tags scored in the survey's frame: the truth moved by the best rigid motion of the surveyed
// anchors onto the taped ones (the frame a survey defines; no range can see a rigid motion).
struct FrameScore {
  int fixes = 0;
  double mean_m = 0.0, late_m = 0.0, covered[2] = {0.0, 0.0};
};

struct Outcome {
  Score score;          // in the motion-capture frame
  FrameScore survey;    // in the survey's frame
  double frame_m = 0.0; // the survey's frame error (frame_error)
  double anchors_before_m = 0.0, anchors_after_m = 0.0;
  double shape_before_m = 0.0, shape_after_m = 0.0;  // after the best rigid alignment
  int maps = 0;
};

Outcome run_taped(const real_data::Run& run, unsigned seed, bool refine) {
  const auto taped = taped_map(run, kTapeErrorM, kTapeSigmaM, seed);
  TapedMapSession session(taped, lias_refiner_options(), refine ? kRefinePeriodS : 1e9);
  ReplayConfig config = lias_node_config(3);
  config.map_for = session.hook();
  const test::Rigid2d into_survey = survey_frame(run, taped);
  Outcome o;
  int late = 0;
  config.on_fix = [&](std::size_t index, const TagUpdate& u, const localization::Fix& f) {
    if (!f.ok) return;
    const Eigen::Vector2d e = f.position.head<2>() - into_survey.apply(u.truth.head<2>());
    ++o.survey.fixes;
    o.survey.mean_m += e.norm();
    if (3 * index >= 2 * run.updates.size()) {
      o.survey.late_m += e.norm();
      ++late;
    }
    for (int k = 0; k < 2; ++k) o.survey.covered[k] += std::fabs(e[k]) <= 3.0 * std::sqrt(f.covariance(k, k));
  };
  o.score = replay(run, config);
  o.survey.mean_m /= std::max(1, o.survey.fixes);
  o.survey.late_m /= std::max(1, late);
  for (double& c : o.survey.covered) c /= std::max(1, o.survey.fixes);
  o.frame_m = frame_error(run, taped);
  o.anchors_before_m = mean_anchor_error(run, taped);
  o.anchors_after_m = mean_anchor_error(run, session.map());
  o.shape_before_m = aligned_anchor_error(run, taped);
  o.shape_after_m = aligned_anchor_error(run, session.map());
  o.maps = session.maps_published();
  return o;
}

void print(const char* label, unsigned seed, const Outcome& o) {
  std::printf("[lias taped] %s, seed %u: survey frame: tags mean %.4f m, last third %.4f m, 3-sigma x %.1f %% y %.1f "
              "%%, fixed %d/%d; mocap frame: tags mean %.4f m (the survey's frame error %.3f m); anchors %.3f -> "
              "%.3f m (shape %.3f -> %.3f m), %d refined maps\n",
              label, seed, o.survey.mean_m, o.survey.late_m, 100.0 * o.survey.covered[0], 100.0 * o.survey.covered[1],
              o.score.fixed, o.score.updates, o.score.mean_horizontal_m, o.frame_m, o.anchors_before_m,
              o.anchors_after_m, o.shape_before_m, o.shape_after_m, o.maps);
}

TEST(LiasTapedMap, TagTrafficRefinesTheMapToTheSurveyedAccuracy) {
  const real_data::Run run = load_run(std::string(UWB_REAL_DATA_DIR) + "/lias_dynamic_fast");
  const Outcome taped = run_taped(run, 1, false);
  print("taped map as it is", 1, taped);
  const Outcome refined = run_taped(run, 1, true);
  print("refined from the tags", 1, refined);
  EXPECT_EQ(refined.score.fixed, refined.score.updates);
  EXPECT_LE(refined.survey.mean_m, 0.08);
  EXPECT_LE(refined.survey.late_m, 0.075);
  EXPECT_GE(refined.survey.covered[0], 0.95);
  EXPECT_GE(refined.survey.covered[1], 0.95);
  EXPECT_LT(refined.survey.mean_m, taped.survey.mean_m);
  EXPECT_LT(refined.shape_after_m, 0.4 * refined.shape_before_m);
}

// Other tape surveys of the same run. In the motion-capture frame each carries its survey's frame
// error (the mean of the tape errors moves the whole map, and no range can see a rigid motion).
TEST(LiasTapedMap, OtherSurveysOfTheSameRun) {
  const real_data::Run run = load_run(std::string(UWB_REAL_DATA_DIR) + "/lias_dynamic_fast");
  for (unsigned seed = 2; seed <= 6; ++seed) {
    const Outcome refined = run_taped(run, seed, true);
    print("refined from the tags", seed, refined);
    EXPECT_EQ(refined.score.fixed, refined.score.updates) << "seed " << seed;
    EXPECT_LE(refined.survey.mean_m, 0.085) << "seed " << seed;
    EXPECT_LT(refined.shape_after_m, 0.4 * refined.shape_before_m) << "seed " << seed;
  }
}

// The matrix as a property (taped_matrix.hpp; lias_taped_matrix prints it for any seeds): ten tape
// surveys x 2-D and 3-D, each run with and without the refinement. The goal is that a refined map
// never costs the tags: in every third of every run no worse than the taped map alone. Over seeds
// 1-20 the worst third is +0.0046 m (the first third of a tape that happens to be nearly rigid,
// where the first refined maps cost a few millimetres before the later ones pay), so each third
// is held to +0.006 m while the run as a whole must be better on average by 0.01 m.
TEST(LiasTapedMap, RefinementHelpsTheTagsAcrossSeedsAndDimensions) {
  const real_data::Run run = load_run(std::string(UWB_REAL_DATA_DIR) + "/lias_dynamic_fast");
  double off_sum = 0.0, refined_sum = 0.0;
  int runs = 0;
  for (int dims : {2, 3})
    for (unsigned seed = 1; seed <= 10; ++seed) {
      TapedCase c{seed, dims, false};
      const TapedScore off = run_taped_case(run, c);
      c.refine = true;
      const TapedScore r = run_taped_case(run, c);
      const std::string at = std::to_string(dims) + "-D seed " + std::to_string(seed);
      EXPECT_EQ(r.fixes, r.updates) << at;
      EXPECT_GE(r.covered, 0.95) << at;
      EXPECT_LT(r.shape_after_m, 0.4 * r.shape_before_m) << at;
      EXPECT_LE(r.frame_removed_m, 0.08) << at;  // the surveyed map: 0.067 m; worst over seeds 1-20: 0.074 m
      for (int k = 0; k < 3; ++k) EXPECT_LE(r.third[k], off.third[k] + 0.006) << at << ", third " << k;
      off_sum += off.mean_m;
      refined_sum += r.mean_m;
      ++runs;
    }
  std::printf("[lias taped] %d runs: tags %.4f m on the taped map alone, %.4f m refined\n", runs, off_sum / runs,
              refined_sum / runs);
  EXPECT_LT(refined_sum / runs, off_sum / runs - 0.01);
}

// A poor tape (0.4 m per anchor, shape error ~0.37 m): the refined map's shape is near the
// surveyed one in every run, and the tags gain on average. A tape whose errors happen to be nearly
// one rigid motion (seed 6) leaves the localizer alone at 0.071 m, and there the refined map does
// no better (0.071 m, its last third 0.008 m worse): no run may be worse on the whole.
TEST(LiasTapedMap, APoorTapeIsMadeUpForAcrossSeeds) {
  const real_data::Run run = load_run(std::string(UWB_REAL_DATA_DIR) + "/lias_dynamic_fast");
  double off_sum = 0.0, refined_sum = 0.0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    TapedCase c{seed, 2, false, true, 0.4};
    const TapedScore off = run_taped_case(run, c);
    c.refine = true;
    const TapedScore r = run_taped_case(run, c);
    EXPECT_LT(r.shape_after_m, 0.07) << "seed " << seed;
    EXPECT_LE(r.mean_m, off.mean_m + 0.002) << "seed " << seed;
    off_sum += off.mean_m;
    refined_sum += r.mean_m;
  }
  std::printf("[lias taped] 0.4 m tape, 10 runs: tags %.4f m on the taped map alone, %.4f m refined\n", off_sum / 10,
              refined_sum / 10);
  EXPECT_LT(refined_sum, off_sum - 10 * 0.03);
}

}  // namespace
}  // namespace uwb::real_data
