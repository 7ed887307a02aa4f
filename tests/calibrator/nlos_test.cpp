// NLOS outliers (10 % of pairs, +0.3 m to +3 m): Robust against the outlier-free bound, Paper beside it.
#include "monte_carlo.hpp"

#include <gtest/gtest.h>

namespace uwb::calibration {
namespace {

using sim::Case;
using sim::Layout;

struct NlosParam {
  int anchors;
  Layout layout;
  bool exact;        // exactly 10 % of the pairs each round, or each pair with probability 0.1
  double max_ratio;  // Robust RMSE / sqrt(outlier-free CRLB)
};

struct NlosName {
  std::string operator()(const ::testing::TestParamInfo<NlosParam>& p) const {
    return std::string(p.param.layout == Layout::Square ? "Square" : "Random") + std::to_string(p.param.anchors) +
           (p.param.exact ? "Exact" : "Bernoulli");
  }
};

class NlosAccuracy : public ::testing::TestWithParam<NlosParam> {};

TEST_P(NlosAccuracy, RobustStaysNearTheOutlierFreeBoundAndBeatsPaper) {
  Case c;
  c.anchors = GetParam().anchors;
  c.layout = GetParam().layout;
  c.noise.nlos_fraction = 0.10;
  c.noise.nlos_exact = GetParam().exact;
  c.seed = 2000u + static_cast<std::uint32_t>(c.anchors) + (c.layout == Layout::Random ? 7u : 0u);
  const sim::Outcome robust = sim::run_case(c, Options{});
  sim::print_outcome(GetParam().exact ? "Robust, 10% NLOS exact" : "Robust, 10% NLOS Bernoulli", c, robust);
  Options paper;
  paper.method = Method::Paper;
  Case c_paper = c;
  c_paper.trials = 300;  // Paper only needs to be shown worse; Ceres at 16 anchors is the slow part
  const sim::Outcome plain = sim::run_case(c_paper, paper);
  sim::print_outcome(GetParam().exact ? "Paper, 10% NLOS exact" : "Paper, 10% NLOS Bernoulli", c_paper, plain);
  // Refusals are allowed only where an outlier cannot be located (rare at these sizes). Bernoulli
  // at 8 anchors: an anchor has 4 or more of its 7 pairs NLOS in ~2.2 % of rounds (refused: which
  // 3 agree is then not evidence enough), and ~1 % more have an unchecked pair or two rival maps.
  EXPECT_LE(robust.refused, c.trials / (GetParam().exact ? 50 : 20)) << robust.first_refusal;
  EXPECT_EQ(robust.refused, robust.refused_ambiguous) << robust.first_refusal;
  if (GetParam().max_ratio > 0.0) {
    EXPECT_LE(robust.ratio(), GetParam().max_ratio);
  }
  EXPECT_GT(plain.ratio(), 5.0 * robust.ratio());
  EXPECT_GE(robust.nlos_flagged, robust.nlos_pairs * 95 / 100);  // the discounted list names them
}

// Exactly 10 %: the brief's case. Bernoulli: the same mean, but some rounds concentrate NLOS on
// one anchor or one weak part of the network. A few such rounds, solved wrong by metres, decide
// the RMSE of a thousand; Robust keeps the map that explains the most ranges (consensus cost over
// several starts, refined with a tail that does not pull) and refuses where the round cannot
// tell which ranges are NLOS (most of one anchor's pairs disagree, or two maps fit equally well).
INSTANTIATE_TEST_SUITE_P(Layouts, NlosAccuracy,
                         ::testing::Values(NlosParam{8, Layout::Square, true, 1.5},
                                           NlosParam{8, Layout::Random, true, 1.5},
                                           NlosParam{16, Layout::Square, true, 1.5},
                                           NlosParam{16, Layout::Random, true, 1.5},
                                           NlosParam{8, Layout::Square, false, 1.5},
                                           NlosParam{8, Layout::Random, false, 1.5},
                                           NlosParam{16, Layout::Square, false, 1.5},
                                           NlosParam{16, Layout::Random, false, 1.5}),
                         NlosName{});

TEST(NlosFourAnchors, AnOutlierThatCannotBeLocatedIsRefusedNotSolvedWrong) {
  // 4 anchors in 2-D: 6 pairs for 5 coordinates, one redundant pair. One NLOS pair makes the
  // round inconsistent, but any of the six could be the long one: Robust refuses instead of
  // publishing a map that is wrong by metres; Paper publishes it.
  for (Layout layout : {Layout::Square, Layout::Random}) {
    Case c;
    c.anchors = 4;
    c.layout = layout;
    c.noise.nlos_fraction = 0.10;  // exactly one of the 6 pairs
    c.noise.nlos_exact = true;
    c.seed = 2004u + (layout == Layout::Random ? 7u : 0u);
    const sim::Outcome robust = sim::run_case(c, Options{});
    sim::print_outcome("Robust, one NLOS pair of 6", c, robust);
    Options paper;
    paper.method = Method::Paper;
    const sim::Outcome plain = sim::run_case(c, paper);
    sim::print_outcome("Paper, one NLOS pair of 6", c, plain);
    // Random layouts have weak pairs whose NLOS bends the shape without showing in the residuals:
    // those cannot even be detected, so fewer are refused there.
    EXPECT_GE(robust.refused_ambiguous, c.trials * (layout == Layout::Square ? 95 : 85) / 100) << robust.first_refusal;
    EXPECT_NE(robust.first_refusal.find("NLOS"), std::string::npos) << robust.first_refusal;
    EXPECT_GT(plain.solved, c.trials * 3 / 4);
    EXPECT_GT(plain.rmse_per_anchor(4), 0.3);  // what publishing would have meant
  }
}

}  // namespace
}  // namespace uwb::calibration

namespace uwb::calibration {
namespace {

TEST(NlosSixAnchors, EveryRoundIsAnswered) {
  // What real teams deploy: 6 anchors in 2-D, 2 of the 15 pairs NLOS (+0.3..+3 m), sigma 5 cm,
  // published as the deployment does (refuse_ambiguous_outliers: false), 1000 rounds each.
  //
  // With 5 partners an anchor with 2 NLOS pairs keeps 3 clean ones, one more than it needs: a
  // wrong place where the 2 NLOS ranges and one clean range meet within the noise explains the
  // round as well as the right one, and now and then better (its robust cost lower than the
  // truth's). No choice can tell those rounds; the calibrator names them ("ambiguous outlier") and
  // grows the suspects' covariance to the rival map. So the RMSE over all rounds is set by a few
  // such rounds (measured: square 4.46 x, random 16.3 x the outlier-free bound), and what is
  // checked is what a user can rely on:
  // - every round answered, the NLOS pairs discounted;
  // - the rounds not flagged at the bound (measured: square 1.20 x, random 1.26 x);
  // - the flagged rounds inside their grown covariance (measured: 35 of 36, 266 of 273);
  // - gross errors (beyond 3 sigma of the bound of the ranges without the NLOS pairs) rare
  //   (measured: 2 and 16 of 1000; before the suspects' other places were tried, 1 and 21).
  struct Expect {
    sim::Layout layout;
    double max_unflagged_ratio;
    int max_gross;
  };
  for (const Expect e : {Expect{sim::Layout::Square, 1.3, 5}, Expect{sim::Layout::Random, 1.4, 25}}) {
    sim::Case c;
    c.anchors = 6;
    c.layout = e.layout;
    c.trials = 1000;
    c.noise.nlos_fraction = 2.0 / 15.0;
    c.noise.nlos_exact = true;
    c.seed = 2006u + (e.layout == sim::Layout::Random ? 7u : 0u);
    Options o;
    o.refuse_ambiguous_outliers = false;  // the deployment's default
    const sim::Outcome robust = sim::run_case(c, o);
    sim::print_outcome("Robust, 2 NLOS pairs of 15", c, robust);
    EXPECT_EQ(robust.solved, c.trials) << robust.first_refusal;
    EXPECT_GE(robust.nlos_flagged, robust.nlos_pairs * 98 / 100);
    EXPECT_LE(robust.unflagged_ratio(), e.max_unflagged_ratio);
    EXPECT_GE(robust.flagged_covered, robust.flagged * 95 / 100);
    EXPECT_LE(robust.gross, e.max_gross);
  }
}

}  // namespace
}  // namespace uwb::calibration
