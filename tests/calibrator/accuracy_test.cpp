// Accuracy of Robust against the Cramer-Rao bound (outlier-free rounds), 1000 seeded trials a case.
#include "monte_carlo.hpp"

#include <gtest/gtest.h>

namespace uwb::calibration {
namespace {

using sim::Case;
using sim::Layout;

struct AccuracyParam {
  int anchors;
  Layout layout;
};

struct CaseName {
  std::string operator()(const ::testing::TestParamInfo<AccuracyParam>& p) const {
    return std::string(p.param.layout == Layout::Square ? "Square" : "Random") + std::to_string(p.param.anchors);
  }
};

class CleanAccuracy : public ::testing::TestWithParam<AccuracyParam> {};

TEST_P(CleanAccuracy, RobustWithinTenPercentOfTheBound) {
  Case c;
  c.anchors = GetParam().anchors;
  c.layout = GetParam().layout;
  c.seed = 1000u + static_cast<std::uint32_t>(c.anchors) + (c.layout == Layout::Random ? 7u : 0u);
  const sim::Outcome o = sim::run_case(c, Options{});
  sim::print_outcome("Robust, outlier-free", c, o);
  EXPECT_EQ(o.refused, 0) << o.first_refusal;
  EXPECT_LE(o.ratio(), 1.10);
  EXPECT_GE(o.ratio(), 0.90);  // an estimator far below the bound would mean a broken harness
  // The reported covariance is honest: its trace is close to the bound's.
  const double reported = o.sum_reported_trace / o.sum_crlb;
  std::printf("[ MC ] reported covariance trace / CRLB trace = %.3f\n", reported);
  EXPECT_GT(reported, 0.8);
  EXPECT_LT(reported, 1.25);
}

INSTANTIATE_TEST_SUITE_P(Layouts, CleanAccuracy,
                         ::testing::Values(AccuracyParam{4, Layout::Square}, AccuracyParam{8, Layout::Square},
                                           AccuracyParam{16, Layout::Square}, AccuracyParam{4, Layout::Random},
                                           AccuracyParam{8, Layout::Random}, AccuracyParam{16, Layout::Random}),
                         CaseName{});

TEST(CleanAccuracy, PaperIsNearTheBoundWithoutOutliersToo) {
  // Plain least squares is efficient on clean, equal-sigma data when every anchor but 0 and 1 is
  // at +y (the seed's assumption): a sanity check of the harness.
  Case c;
  c.anchors = 8;
  c.layout = Layout::Square;
  c.seed = 77;
  Options o;
  o.method = Method::Paper;
  const sim::Outcome out = sim::run_case(c, o);
  sim::print_outcome("Paper, outlier-free", c, out);
  EXPECT_EQ(out.refused, 0) << out.first_refusal;
  EXPECT_LE(out.ratio(), 1.15);
}

}  // namespace
}  // namespace uwb::calibration
