#include <gtest/gtest.h>

#include <cmath>

#include "uwb/localization/chi_square.hpp"

namespace uwb::localization {
namespace {

TEST(ChiSquare, QuantilesMatchTables) {
  EXPECT_NEAR(chi_square_quantile_upper(0.05, 1), 3.841459, 1e-5);
  EXPECT_NEAR(chi_square_quantile_upper(0.001, 1), 10.827566, 1e-5);
  EXPECT_NEAR(chi_square_quantile_upper(0.001, 2), -2.0 * std::log(0.001), 1e-8);
  EXPECT_NEAR(chi_square_quantile_upper(0.01, 10), 23.209251, 1e-5);
  EXPECT_NEAR(chi_square_quantile_upper(0.001, 30), 59.703064, 1e-5);  // even dof: closed form
  EXPECT_NEAR(chi_square_quantile_upper(0.5, 3), 2.365974, 1e-5);
}

TEST(ChiSquare, UpperTailIsTheInverse) {
  for (int dof = 1; dof <= 32; ++dof) {
    for (double p : {1e-6, 1e-3, 0.1, 0.9}) {
      EXPECT_NEAR(chi_square_upper_tail(chi_square_quantile_upper(p, dof), dof), p,
                  1e-9 + 1e-7 * p);
    }
  }
  EXPECT_EQ(chi_square_upper_tail(0.0, 4), 1.0);
}

TEST(ChiSquare, BadArgumentsGiveNaN) {
  EXPECT_TRUE(std::isnan(chi_square_quantile_upper(0.0, 3)));
  EXPECT_TRUE(std::isnan(chi_square_quantile_upper(1.0, 3)));
  EXPECT_TRUE(std::isnan(chi_square_quantile_upper(0.1, 0)));
  EXPECT_TRUE(std::isnan(chi_square_upper_tail(-1.0, 3)));
}

}  // namespace
}  // namespace uwb::localization
