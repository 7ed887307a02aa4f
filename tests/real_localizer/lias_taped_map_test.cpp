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

namespace uwb::real_data {
namespace {

constexpr double kTapeErrorM = 0.2;
constexpr double kTapeSigmaM = 0.3;
constexpr double kRefinePeriodS = 5.0;

// The localizer node's options for the LIAS deployment (3-D at tag_height 0.971, range_model defaults).
ReplayConfig node_config() {
  ReplayConfig c;
  c.options.dimensions = 3;
  c.options.tag_height = 0.971;
  c.options.height_prior_sigma_m = 0.3;
  c.options.systematic_sigma_m = 0.07;
  c.options.refuse_ambiguous = false;
  c.options.outliers_long_only = true;
  c.options.outlier_false_alarm = 0.01;
  c.offset = TagOffset::kTracked;
  c.learn_anchor_offsets = true;
  return c;
}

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
  ReplayConfig config = node_config();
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

}  // namespace
}  // namespace uwb::real_data
