// The calibrator on the real TIERS recording (7 static robots, DW1000, motion-capture truth).
// Errors are mean anchor distances after the best 2-D rigid alignment onto the truth.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include <Eigen/QR>

#include "tiers_data.hpp"
#include "uwb/calibration/calibrator.hpp"
#include "uwb/config/deployment.hpp"

namespace uwb::real_data {
namespace {

using calibration::Options;
using calibration::Result;

const TiersSet& tiers() {
  static const TiersSet set = load_tiers(std::string(UWB_REAL_DATA_DIR) + "/tiers_case4_test1");
  return set;
}

// What uwb_calibrator runs with the deployment file's defaults: the robust method and the fitted
// range model (range_model: systematic_sigma_m, offset_sigma_m), offsets estimated.
Options deployment_default() {
  const config::RangeModelConfig model;
  const config::CalibratorConfig calibrator;
  Options o;
  o.estimate_bias = calibrator.estimate_bias;
  o.systematic_sigma_m = model.systematic_sigma_m;
  o.offset_sigma_m = model.offset_sigma_m;
  o.refuse_ambiguous_outliers = calibrator.refuse_ambiguous_outliers;
  return o;
}

double error_of(const Result& r) { return r.ok ? rigid_error_2d(r.anchors, tiers().truth) : 1e9; }

TEST(TiersReal, TheRoundIsAnsweredAndBeatsLeastSquaresWithACommonBias) {
  const auto& set = tiers();
  const Result model = calibration::calibrate(set.anchors, set.round, deployment_default());
  ASSERT_TRUE(model.ok) << model.reason;
  const Result ls = calibration::calibrate(set.anchors, set.round, least_squares(false));
  const Result ls_bias = calibration::calibrate(set.anchors, set.round, least_squares(true));
  Options paper;
  paper.method = calibration::Method::Paper;
  const Result pp = calibration::calibrate(set.anchors, set.round, paper);
  std::printf("TIERS round, mean anchor error after the best 2-D rigid alignment:\n"
              "  robust + range model (default) %.3f m\n  least squares + common bias    %.3f m\n"
              "  least squares, no bias         %.3f m\n  paper                          %.3f m\n",
              error_of(model), error_of(ls_bias), error_of(ls), error_of(pp));
  Options before = deployment_default();  // the model before range_model: sample SDs only
  before.systematic_sigma_m = 0.0;
  before.offset_sigma_m = 0.0;
  before.refuse_ambiguous_outliers = true;
  const Result old = calibration::calibrate(set.anchors, set.round, before);
  std::printf("  robust, sample-SD sigmas only    %s\n  common bias estimated %+.3f m\n",
              old.ok ? std::to_string(error_of(old)).c_str() : ("refused: " + old.reason).c_str(), model.bias_m);
  for (const auto& a : model.anchors)
    std::printf("  anchor %u: range offset %+.3f m (+- %.3f)\n", a.id, a.range_offset,
                std::sqrt(a.range_offset_variance));
  EXPECT_LE(error_of(model), error_of(ls_bias) + 1e-3);
  EXPECT_LT(error_of(model), 0.135);
  for (const auto& a : model.anchors) {
    // Every DW1000 node here reads long (+0.13..+0.27 m per node against motion capture).
    EXPECT_GT(a.range_offset, 0.05) << a.id;
    EXPECT_LT(a.range_offset, 0.4) << a.id;
    EXPECT_GT(a.range_offset_variance, 0.0) << a.id;
  }
}

// Each node's range offset as a bridge's devices[].range_offset would hold it if it had been
// measured: here fitted with the motion-capture truth (least squares over the round's pairs).
std::map<std::uint16_t, double> measured_offsets(const TiersSet& set) {
  std::map<std::uint16_t, int> column;
  for (const auto& a : set.anchors) column.emplace(a.id, static_cast<int>(column.size()));
  Eigen::MatrixXd design = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(set.round.size()),
                                                 static_cast<Eigen::Index>(column.size()));
  Eigen::VectorXd excess(static_cast<Eigen::Index>(set.round.size()));
  for (std::size_t k = 0; k < set.round.size(); ++k) {
    const auto& r = set.round[k];
    const auto row = static_cast<Eigen::Index>(k);
    design(row, column.at(r.from)) = design(row, column.at(r.to)) = 1.0;
    excess(row) = r.distance_m - (set.truth.at(r.from) - set.truth.at(r.to)).norm();
  }
  const Eigen::VectorXd o = design.colPivHouseholderQr().solve(excess);
  std::map<std::uint16_t, double> out;
  for (const auto& [id, c] : column) out[id] = o(c);
  return out;
}

TEST(TiersReal, WithTheDevicesOffsetsMeasuredTheRoundIsWithinTheGoal) {
  // What limits the default: the offset all ranges share is poorly determined by a round of free
  // anchors (its SD, from the calibrator's covariance, is printed) and trades for the map's size.
  // With each device's offset measured beforehand (devices[].range_offset, subtracted by the
  // bridge) and estimate_bias off, the same robust solver meets the 0.11 m.
  const auto& set = tiers();
  const Result model = calibration::calibrate(set.anchors, set.round, deployment_default());
  ASSERT_TRUE(model.ok) << model.reason;
  const auto offsets = measured_offsets(set);
  std::vector<calibration::PairRange> corrected = set.round;
  for (auto& r : corrected) r.distance_m -= offsets.at(r.from) + offsets.at(r.to);
  Options known = deployment_default();
  known.estimate_bias = false;
  const Result r = calibration::calibrate(set.anchors, corrected, known);
  ASSERT_TRUE(r.ok) << r.reason;
  std::printf("TIERS round: common bias estimated %+.3f m (sd %.3f m); the devices' mean offset against the "
              "truth %+.3f m a pair\n  with measured device offsets: %.3f m (default, offsets estimated: %.3f m)\n",
              model.bias_m, model.bias_stddev_m, 2.0 * [&] {
                double sum = 0.0;
                for (const auto& [id, o] : offsets) sum += o;
                return sum / static_cast<double>(offsets.size());
              }(), error_of(r), error_of(model));
  EXPECT_GT(model.bias_stddev_m, 0.04);  // the round alone cannot pin the common offset
  EXPECT_LE(error_of(r), 0.11);
}

// The devices' offsets measured as a team would measure them: one survey round with every anchor
// fixed at its surveyed position (here the motion capture), offsets estimated; the map's
// range_offset of each anchor is what its devices[].range_offset then subtracts.
std::map<std::uint16_t, double> surveyed_offsets(const TiersSet& set, const std::vector<calibration::PairRange>& round) {
  std::vector<calibration::AnchorSpec> fixed = set.anchors;
  for (auto& a : fixed) {
    a.fixed = true;
    a.position = set.truth.at(a.id);
  }
  const Result survey = calibration::calibrate(fixed, round, deployment_default());
  EXPECT_TRUE(survey.ok) << survey.reason;
  std::map<std::uint16_t, double> out;
  for (const auto& a : survey.anchors) out[a.id] = a.range_offset;
  return out;
}

TEST(TiersReal, OffsetsSurveyedOnceCarryToTheLaterWindows) {
  const auto& set = tiers();
  const auto offsets = surveyed_offsets(set, window_round(set, 0.0, 2.0));
  Options known = deployment_default();
  known.estimate_bias = false;
  double sum_known = 0.0, sum_default = 0.0;
  int windows = 0;
  for (double t0 = 4.0; t0 + 2.0 <= 34.0; t0 += 2.0, ++windows) {
    std::vector<calibration::PairRange> round = window_round(set, t0, 2.0);
    const Result plain = calibration::calibrate(set.anchors, round, deployment_default());
    for (auto& r : round) r.distance_m -= offsets.at(r.from) + offsets.at(r.to);
    const Result r = calibration::calibrate(set.anchors, round, known);
    ASSERT_TRUE(r.ok) << "window at " << t0 << " s: " << r.reason;
    sum_known += error_of(r);
    sum_default += error_of(plain);
  }
  std::printf("TIERS, offsets surveyed on the first 2 s, %d later windows of 2 s: mean error %.3f m "
              "(offsets estimated each round: %.3f m)\n", windows, sum_known / windows, sum_default / windows);
  // The robots stand still here, so the survey saw the same geometry as the later windows: its
  // offsets also carry the pairs' own systematic errors, which a survey elsewhere would not.
  EXPECT_LE(sum_known / windows, 0.11);
  EXPECT_LT(sum_known, sum_default);
}

// As the calibrator node runs its rounds: each map's device offsets are the next round's prior
// (calibration::carry_offsets, over the 2 s between windows). The goal (the windows after
// the first 10 s at <= 0.10 m) is not in this recording: see the assertion's comment.
TEST(TiersReal, OffsetsCarriedAcrossRoundsAreNoWorseThanEachRoundAlone) {
  const auto& set = tiers();
  calibration::Calibrator model(deployment_default());
  std::vector<calibration::AnchorEstimate> last;
  std::vector<calibration::AnchorPosition> previous;
  double sum_carried = 0.0, sum_alone = 0.0, first_sd = 0.0, last_sd = 0.0;
  int later = 0, steps = 0;
  for (double t0 = 0.0; t0 + 2.0 <= 34.0; t0 += 2.0) {
    const auto round = window_round(set, t0, 2.0);
    const auto carried = calibration::carry_offsets(last, 2.0);
    const Result r = model.calibrate(set.anchors, round, previous.empty() ? nullptr : &previous, &carried);
    ASSERT_TRUE(r.ok) << "window at " << t0 << " s: " << r.reason;
    steps += static_cast<int>(r.offset_steps.size());
    if (last.empty()) first_sd = r.bias_stddev_m;
    last_sd = r.bias_stddev_m;
    if (t0 >= 10.0) {
      sum_carried += error_of(r);
      sum_alone += error_of(calibration::calibrate(set.anchors, round, deployment_default()));
      ++later;
    }
    last = r.anchors;
    previous = r.positions();
  }
  std::printf("TIERS, 2 s windows with the offsets carried from round to round: the %d windows after the first "
              "10 s at %.3f m (each alone: %.3f m); common offset SD %.3f m in the first round, %.3f m in the "
              "last; %d offset steps flagged\n",
              later, sum_carried / later, sum_alone / later, first_sd, last_sd, steps);
  // The robots stand still: every window repeats the same pairs' systematic errors, so carrying can
  // only average the windows' small random part. It must not do worse than each window alone (it
  // did, by 0.04 m, while the devices' shares lost their prior: see dense_solver.hpp).
  EXPECT_LE(sum_carried / later, sum_alone / later + 0.005);
  EXPECT_EQ(steps, 0);  // the same devices throughout: no step
  EXPECT_LT(last_sd, first_sd);
}

// (A device stepping between rounds is tested on simulated rounds, tests/calibrator/bias_test.cpp:
// on TIERS' 7 robots one round alone moves a device's offset by 0.03 m for a +0.5 m step, the
// positions and the common offset taking up the rest, so no round here can name it.)

TEST(TiersReal, EveryTwoSecondWindowIsAnsweredAndConsecutiveMapsAgree) {
  const auto& set = tiers();
  calibration::Calibrator model(deployment_default());
  std::vector<calibration::AnchorPosition> previous;
  std::vector<calibration::AnchorEstimate> last;
  double sum = 0.0, worst = 0.0, worst_shift = 0.0, sum_ls = 0.0;
  int windows = 0;
  for (double t0 = 0.0; t0 + 2.0 <= 34.0; t0 += 2.0, ++windows) {
    const auto round = window_round(set, t0, 2.0);
    const Result r = model.calibrate(set.anchors, round, previous.empty() ? nullptr : &previous);
    ASSERT_TRUE(r.ok) << "window at " << t0 << " s: " << r.reason;
    const double e = error_of(r);
    const Result ls = calibration::calibrate(set.anchors, round, least_squares(true));
    ASSERT_TRUE(ls.ok) << "window at " << t0 << " s, least squares: " << ls.reason;
    const double e_ls = error_of(ls);
    EXPECT_LE(e, e_ls + 0.01) << "window at " << t0 << " s";
    if (!last.empty()) worst_shift = std::max(worst_shift, max_shift_2d(last, r.anchors));
    sum += e;
    sum_ls += e_ls;
    worst = std::max(worst, e);
    previous = r.positions();
    last = r.anchors;
  }
  std::printf("TIERS, %d windows of 2 s: mean error %.3f m (least squares + common bias %.3f m), worst %.3f m, "
              "largest move between consecutive maps %.3f m\n",
              windows, sum / windows, sum_ls / windows, worst, worst_shift);
  EXPECT_EQ(windows, 17);
  EXPECT_LT(worst_shift, 0.15);  // the robots stand still: consecutive maps agree
}

}  // namespace
}  // namespace uwb::real_data
