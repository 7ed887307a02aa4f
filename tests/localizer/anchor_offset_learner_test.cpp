// AnchorOffsetLearner: unit behaviour, and Monte Carlo with moving tags under the real-range
// model (as test_offset_monte_carlo: every range errs by N(0, 0.02^2 + 0.07^2), each update's tag
// offset b ~ N(0, 0.15^2) estimated with that prior). Three tags walk through the room (0.1 m per
// update, bouncing off walls 1 m inside the anchors), 5 maps x 1500 updates per case. Clean
// anchors: the learner must not make the fixes worse (RMSE <= 1.05 sqrt(CRLB)). Anchors with
// offsets N(0, 0.06^2): RMSE with the learner against the oracle that knows the offsets (the map
// carries them, variance 0) and against no learner. Thresholds: achieved + margin.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "scenarios.hpp"
#include "uwb/localization/anchor_offset_learner.hpp"
#include "uwb/localization/crlb.hpp"
#include "uwb/localization/localizer.hpp"

namespace uwb::localization {
namespace {

constexpr double kStated = 0.02;
constexpr double kSystematic = 0.07;
constexpr double kOffsetSigma = 0.15;
constexpr double kAnchorSpread = 0.06;
const OffsetPrior kPrior{0.0, kOffsetSigma * kOffsetSigma};
constexpr double kLearnerOverOracle = 1.07;  // after 300 updates; achieved 1.00..1.04

Options model_options(int dimensions) {
  Options o;
  o.dimensions = dimensions;
  o.tag_height = 1.0;
  o.systematic_sigma_m = kSystematic;
  o.refuse_ambiguous = false;
  o.outliers_long_only = true;
  o.outlier_false_alarm = 0.01;
  return o;
}

std::vector<AnchorOffsetLearner::MapAnchor> map_of(const std::vector<AnchorRange>& ranges) {
  std::vector<AnchorOffsetLearner::MapAnchor> map;
  for (const auto& r : ranges) map.push_back({r.anchor_id, r.range_offset_m, r.range_offset_variance_m2});
  return map;
}

TEST(AnchorOffsetLearner, NothingAppliedBeforeLearningAndResetOnANewMap) {
  const auto anchors = test::anchor_layout(8, 2);
  auto ranges = test::exact_ranges(anchors, Eigen::Vector3d(3.0, 4.0, 1.0), kStated);
  AnchorOffsetLearner learner;
  EXPECT_FALSE(learner.set_map(map_of(ranges)));
  auto applied = ranges;
  learner.apply(applied, 0.0);
  EXPECT_EQ(applied[0].range_offset_m, 0.0);
  EXPECT_FALSE(learner.estimate(100, 0.0).has_value());
  // Anchor 100 reads 0.1 m long: a consistent, redundant fix is learnt from.
  ranges[0].distance_m += 0.1;
  const Options options = model_options(2);
  const Localizer localizer(options);
  const Fix fix = localizer.solve(ranges, kPrior);
  ASSERT_TRUE(fix.ok && fix.consistent && fix.rejected_count == 0);
  EXPECT_TRUE(learner.learn(7, 1.0, ranges, fix, options));
  const auto e = learner.estimate(100, 1.0);
  ASSERT_TRUE(e.has_value());
  EXPECT_GT(e->offset_m, 0.0);
  EXPECT_LT(e->variance_m2, kAnchorSpread * kAnchorSpread);
  double sum = 0.0;  // the gauge: deviations from the anchors' mean
  for (const auto& r : ranges) sum += learner.estimate(r.anchor_id, 1.0)->offset_m;
  EXPECT_NEAR(sum, 0.0, 1e-12);
  // A fix without redundancy (3 ranges in 2-D: fewer than dimensions + 2) is not learnt from.
  std::vector<AnchorRange> three(ranges.begin(), ranges.begin() + 3);
  EXPECT_FALSE(learner.learn(7, 2.0, three, localizer.solve(three, kPrior), options));
  // Same map again: kept; the map's offsets estimated anew: carried over (nothing dropped); a
  // map of other anchors: dropped.
  EXPECT_FALSE(learner.set_map(map_of(ranges)));
  EXPECT_TRUE(learner.estimate(100, 1.0).has_value());
  auto calibrated = map_of(ranges);
  calibrated[0].range_offset_m = 0.1;
  calibrated[0].range_offset_variance_m2 = 0.0004;
  EXPECT_FALSE(learner.set_map(calibrated));
  EXPECT_TRUE(learner.estimate(100, 1.0).has_value());
  auto others = calibrated;
  others.pop_back();
  EXPECT_TRUE(learner.set_map(others));
  EXPECT_FALSE(learner.estimate(100, 1.0).has_value());
}

// A new map with the same anchors and other offsets: what the fixes said is about each range's
// whole offset (map + learnt), so the whole offset the learner applies stays where the fixes put
// it when the new map's estimate is weak; with a strong one it moves to the new map's.
TEST(AnchorOffsetLearner, ANewMapsOffsetsReExpressWhatWasLearnt) {
  const auto anchors = test::anchor_layout(8, 2);
  const Options options = model_options(2);
  const Localizer localizer(options);
  AnchorOffsetLearner learner;
  const auto probe = test::exact_ranges(anchors, Eigen::Vector3d(3.0, 4.0, 1.0), kStated);
  learner.set_map(map_of(probe));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> place(1.0, 7.0);
  for (int k = 0; k < 400; ++k) {
    auto ranges = test::exact_ranges(anchors, Eigen::Vector3d(place(rng), place(rng), 1.0), kStated);
    ranges[0].distance_m += 0.08;  // anchor 100 reads 8 cm long
    const Fix fix = localizer.solve(ranges, OffsetPrior{0.0, kFreeOffset});
    ASSERT_TRUE(fix.ok);
    learner.learn(1, 0.1 * k, ranges, fix, options);
  }
  const auto whole = [&](const std::vector<AnchorOffsetLearner::MapAnchor>& map) {
    auto applied = probe;
    for (std::size_t i = 0; i < applied.size(); ++i) applied[i].range_offset_m = map[i].range_offset_m;
    learner.apply(applied, 40.0);
    return applied[0].range_offset_m - applied[1].range_offset_m;
  };
  const double before = whole(map_of(probe));
  EXPECT_NEAR(before, 0.08, 0.02);
  auto weak = map_of(probe);
  weak[0].range_offset_m = 0.03;
  weak[0].range_offset_variance_m2 = 1.0;
  EXPECT_FALSE(learner.set_map(weak));
  EXPECT_NEAR(whole(weak), before, 0.005);
  auto strong = weak;  // every anchor's offset known (the data see only their differences)
  strong[0].range_offset_m = 0.05;
  for (auto& a : strong) a.range_offset_variance_m2 = 1e-8;
  EXPECT_FALSE(learner.set_map(strong));
  EXPECT_NEAR(whole(strong), 0.05, 0.005);
}

struct Walker {
  Eigen::Vector3d position;
  Eigen::Vector2d heading;
};

enum class Mode { kNone, kLearner, kOracle };

struct Outcome {
  double rmse = 0.0, bound = 0.0;  // sqrt of the mean squared error / of the mean CRLB trace
  int failed = 0, trials = 0;
};

// One case: maps x updates, tags walking; offsets drawn per map with SD `spread` (0 = clean).
Outcome run_case(int dimensions, int anchor_count, double spread, Mode mode, int burn_in) {
  const Options options = model_options(dimensions);
  const Localizer localizer(options);
  const auto anchors = test::anchor_layout(anchor_count, dimensions);
  std::mt19937_64 rng(777u + 13u * anchor_count + dimensions);  // same draws for every mode
  std::normal_distribution<double> unit(0.0, 1.0);
  double sum_error2 = 0.0, sum_bound = 0.0;
  Outcome out;
  for (int map = 0; map < 5; ++map) {
    std::vector<double> offset(anchors.size());
    for (double& o : offset) o = spread * unit(rng);
    auto ranges = test::exact_ranges(anchors, Eigen::Vector3d::Zero(), kStated);
    if (mode == Mode::kOracle) {
      for (std::size_t i = 0; i < ranges.size(); ++i) ranges[i].range_offset_m = offset[i];
    }
    AnchorOffsetLearner learner;
    learner.set_map(map_of(ranges));
    std::vector<Walker> tags;
    for (int t = 0; t < 3; ++t) {
      const double z = dimensions == 3 ? 1.0 + 0.4 * t : 1.0;
      tags.push_back({Eigen::Vector3d(2.0 + 3.0 * t, 5.0, z), Eigen::Vector2d(0.6, 0.8)});
    }
    for (int k = 0; k < 1500; ++k) {
      Walker& w = tags[static_cast<std::size_t>(k % 3)];
      w.heading = (w.heading + 0.3 * Eigen::Vector2d(unit(rng), unit(rng))).normalized();
      for (int axis = 0; axis < 2; ++axis) {
        const double next = w.position[axis] + 0.1 * w.heading[axis];
        if (next < 1.0 || next > 9.0) w.heading[axis] = -w.heading[axis];
        w.position[axis] += 0.1 * w.heading[axis];
      }
      const double b = kOffsetSigma * unit(rng);
      auto input = ranges;
      for (std::size_t i = 0; i < input.size(); ++i) {
        input[i].distance_m = (w.position - anchors[i]).norm() + offset[i] + b +
                              std::hypot(kStated, kSystematic) * unit(rng);
      }
      if (mode == Mode::kLearner) learner.apply(input, 0.1 * k);
      const Fix fix = localizer.solve(input, kPrior);
      if (mode == Mode::kLearner) learner.learn(static_cast<std::uint16_t>(k % 3), 0.1 * k, input, fix, options);
      if (k < burn_in) continue;
      ++out.trials;
      if (!fix.ok) {
        ++out.failed;
        continue;
      }
      sum_error2 += (fix.position - w.position).squaredNorm();
      sum_bound += crlb(w.position, ranges, options, kPrior.variance_m2).trace;
    }
  }
  const double n = std::max(1, out.trials - out.failed);
  out.rmse = std::sqrt(sum_error2 / n);
  out.bound = std::sqrt(sum_bound / n);
  return out;
}

struct Case {
  int dimensions;
  int anchors;
};

class LearnerMonteCarlo : public testing::TestWithParam<Case> {};

TEST_P(LearnerMonteCarlo, CleanStaysAtTheBoundOffsetsComeCloseToTheOracle) {
  const Case c = GetParam();
  const Outcome clean_none = run_case(c.dimensions, c.anchors, 0.0, Mode::kNone, 0);
  const Outcome clean = run_case(c.dimensions, c.anchors, 0.0, Mode::kLearner, 0);
  const Outcome none = run_case(c.dimensions, c.anchors, kAnchorSpread, Mode::kNone, 0);
  const Outcome oracle = run_case(c.dimensions, c.anchors, kAnchorSpread, Mode::kOracle, 0);
  const Outcome learnt = run_case(c.dimensions, c.anchors, kAnchorSpread, Mode::kLearner, 0);
  const Outcome settled = run_case(c.dimensions, c.anchors, kAnchorSpread, Mode::kLearner, 300);
  const Outcome oracle_settled = run_case(c.dimensions, c.anchors, kAnchorSpread, Mode::kOracle, 300);
  std::printf("[anchor offsets] %dD %d anchors: clean RMSE/sqrt(CRLB) %.4f without the learner, "
              "%.4f with it; offsets SD %.2f m: RMSE no learner %.4f, learner %.4f (after 300 "
              "updates %.4f), oracle %.4f (%.4f) m; learner/oracle %.3f (%.3f)\n",
              c.dimensions, c.anchors, clean_none.rmse / clean_none.bound, clean.rmse / clean.bound,
              kAnchorSpread, none.rmse, learnt.rmse, settled.rmse, oracle.rmse, oracle_settled.rmse,
              learnt.rmse / oracle.rmse, settled.rmse / oracle_settled.rmse);
  for (const Outcome* o : {&clean, &none, &oracle, &learnt}) EXPECT_EQ(o->failed, 0);
  EXPECT_LE(clean.rmse / clean.bound, 1.05);
  EXPECT_LE(clean.rmse, 1.02 * clean_none.rmse);
  EXPECT_LT(learnt.rmse, none.rmse);
  EXPECT_LE(learnt.rmse / oracle.rmse, 1.12);  // from the first update; achieved 1.01..1.08
  EXPECT_LE(settled.rmse / oracle_settled.rmse, kLearnerOverOracle);
}

std::string case_name(const testing::TestParamInfo<Case>& p) {
  return std::to_string(p.param.dimensions) + "D_" + std::to_string(p.param.anchors) + "anchors";
}

INSTANTIATE_TEST_SUITE_P(MovingTags, LearnerMonteCarlo,
                         testing::Values(Case{2, 4}, Case{2, 8}, Case{3, 8}), case_name);

}  // namespace
}  // namespace uwb::localization
