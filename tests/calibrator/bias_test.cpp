// A common range offset (DWM1001 sites show -0.3 m to +0.05 m): estimated with the positions.
#include "monte_carlo.hpp"

#include <gtest/gtest.h>

#include <random>

namespace uwb::calibration {
namespace {

using sim::Case;
using sim::Layout;

TEST(Bias, SiteOffsetIsRecoveredAndPositionsReachTheBound) {
  for (int n : {8, 16}) {
    Case c;
    c.anchors = n;
    c.layout = Layout::Random;
    c.noise.bias_m = -0.2;
    c.seed = 3000u + static_cast<std::uint32_t>(n);
    Options with_bias;
    with_bias.estimate_bias = true;
    const sim::Outcome o = sim::run_case(c, with_bias);  // CRLB includes the bias as a nuisance
    sim::print_outcome("Robust, bias -0.2 m, estimated", c, o);
    const double mean_bias = o.sum_bias / o.solved;
    const double bias_rmse = std::sqrt(o.sum_sq_bias_error / o.solved);
    const double bias_bound = std::sqrt(o.sum_bias_crlb / o.solved);
    std::printf("[ MC ] bias: mean %.4f m (true -0.2), RMSE %.4f m, sqrt(CRLB) %.4f m, ratio %.3f\n", mean_bias,
                bias_rmse, bias_bound, bias_rmse / bias_bound);
    EXPECT_EQ(o.refused, 0) << o.first_refusal;
    EXPECT_NEAR(mean_bias, -0.2, 3.0 * bias_bound / std::sqrt(o.solved) + 1e-4);
    EXPECT_LE(bias_rmse / bias_bound, 1.10);
    EXPECT_LE(o.ratio(), 1.10);

    const sim::Outcome ignored = sim::run_case(c, Options{});
    sim::print_outcome("Robust, bias -0.2 m, not estimated", c, ignored);
    // Ignored, the offset makes most ranges disagree: such rounds are refused as ambiguous, and
    // what is answered is far from the bound.
    EXPECT_GT(ignored.refused, c.trials / 2);
    if (ignored.solved > 0) {
      EXPECT_GT(ignored.ratio(), 2.0 * o.ratio()) << ignored.first_refusal;
    }
  }
}

TEST(Bias, FourAnchorsCannotDetermineItAndSaySo) {
  const auto anchors = sim::anchor_specs(4);
  const auto truth = sim::square_layout(4, 20.0);
  std::mt19937_64 rng(9);
  const auto round = sim::simulate_round(anchors, truth, sim::NoiseModel{}, rng);
  Options o;
  o.estimate_bias = true;
  const Result r = calibrate(anchors, round.ranges, o);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_FALSE(r.bias_estimated);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.front().find("estimate_bias ignored"), std::string::npos) << r.notes.front();
}

// Device offsets carried from round to round: a device whose offset stepped (re-powered, swapped)
// is named and solved without its carried value; the others keep theirs.
TEST(Bias, ACarriedOffsetThatStepsIsNamedAndDropped) {
  std::mt19937 rng(4242);
  const auto anchors = sim::anchor_specs(8);
  const auto truth = sim::square_layout(8, 10.0);
  Options o;
  o.estimate_bias = true;
  o.offset_sigma_m = 0.06;
  sim::NoiseModel noise;
  noise.sigma_m = 0.02;
  const std::vector<double> offsets{0.15, 0.10, 0.20, 0.12, 0.18, 0.16, 0.09, 0.14};
  const auto round_with = [&](double step_of_3) {
    sim::Round r = sim::simulate_round(anchors, truth, noise, rng);
    for (PairRange& p : r.ranges)
      p.distance_m += offsets[p.from - 1u] + offsets[p.to - 1u] + (p.from == 3 || p.to == 3 ? step_of_3 : 0.0);
    return r.ranges;
  };
  std::vector<CarriedOffset> carried;
  for (std::size_t i = 0; i < offsets.size(); ++i) carried.push_back({anchors[i].id, offsets[i], 0.02 * 0.02});
  Calibrator calibrator(o);
  const Result steady = calibrator.calibrate(anchors, round_with(0.0), nullptr, &carried);
  ASSERT_TRUE(steady.ok) << steady.reason;
  EXPECT_TRUE(steady.offset_steps.empty());
  const Result stepped = calibrator.calibrate(anchors, round_with(0.5), nullptr, &carried);
  ASSERT_TRUE(stepped.ok) << stepped.reason;
  ASSERT_EQ(stepped.offset_steps, std::vector<std::uint16_t>{3});
  EXPECT_NEAR(stepped.anchors[2].range_offset, offsets[2] + 0.5, 0.1);
  EXPECT_NEAR(stepped.anchors[0].range_offset, offsets[0], 0.05);
}

}  // namespace
}  // namespace uwb::calibration
