// The ranging model's statistics against its parameters (seeded Monte Carlo).
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "uwb/sim/ranging.hpp"

namespace uwb::sim {
namespace {

struct Moments {
  double mean = 0.0, sd = 0.0;
  int count = 0;
};

Moments moments(const std::vector<double>& v) {
  Moments m;
  m.count = static_cast<int>(v.size());
  for (double x : v) m.mean += x;
  m.mean /= static_cast<double>(v.size());
  for (double x : v) m.sd += (x - m.mean) * (x - m.mean);
  m.sd = std::sqrt(m.sd / static_cast<double>(v.size()));
  return m;
}

std::vector<double> samples(const RangingModel& model, double d, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> out;
  for (int i = 0; i < n; ++i) {
    if (auto r = sample_range(model, d, rng)) out.push_back(*r);
  }
  return out;
}

TEST(Ranging, MeanAndStddevFollowTheModel) {
  RangingModel m;
  m.sigma = 0.02;
  m.sigma_per_m = 0.003;
  m.offset = -0.1;
  m.bias_per_m = 0.01;
  m.quantum = 0.0;
  const int n = 40000;
  for (double d : {2.0, 10.0}) {
    const Moments got = moments(samples(m, d, n, 7));
    const double sd = 0.02 + 0.003 * d;
    const double expect_mean = d - 0.1 + 0.01 * d;
    EXPECT_NEAR(got.mean, expect_mean, 4.0 * sd / std::sqrt(n)) << "d=" << d;
    EXPECT_NEAR(got.sd, sd, 0.02 * sd) << "d=" << d;
  }
}

TEST(Ranging, QuantisationTruncatesLikeTheFirmware) {
  EXPECT_DOUBLE_EQ(quantise(0.299999, 0.01), 0.29);
  EXPECT_NEAR(quantise(0.29, 0.01), 0.29, 1e-12);   // not 0.28 from 28.999999...
  EXPECT_NEAR(quantise(1.0, 0.01), 1.0, 1e-12);
  EXPECT_NEAR(quantise(3.4567, 0.001), 3.456, 1e-12);
  EXPECT_DOUBLE_EQ(quantise(1.23456, 0.0), 1.23456);

  RangingModel m;
  m.sigma = 0.05;
  m.quantum = 0.01;
  const std::vector<double> v = samples(m, 5.0, 40000, 11);
  for (double x : v) {
    ASSERT_NEAR(x * 100.0, std::round(x * 100.0), 1e-6) << x;
  }
  // Truncation to centimetres costs half a centimetre on average.
  EXPECT_NEAR(moments(v).mean, 5.0 - 0.005, 0.0015);
}

TEST(Ranging, NlosIsAlwaysTooLongAndHasItsRate) {
  RangingModel m;
  m.sigma = 0.0;
  m.quantum = 0.0;
  m.nlos_probability = 0.3;
  m.nlos_min = 0.3;
  m.nlos_max = 2.0;
  const double d = 4.0;
  const std::vector<double> v = samples(m, d, 20000, 3);
  int nlos = 0;
  for (double x : v) {
    ASSERT_GE(x, d - 1e-12);
    if (x > d + 1e-9) {
      ++nlos;
      EXPECT_GE(x - d, 0.3 - 1e-12);
      EXPECT_LE(x - d, 2.0 + 1e-12);
    }
  }
  EXPECT_NEAR(nlos / static_cast<double>(v.size()), 0.3, 0.015);
}

TEST(Ranging, DropoutRate) {
  RangingModel m;
  m.dropout_probability = 0.2;
  const int n = 20000;
  const std::vector<double> v = samples(m, 3.0, n, 5);
  EXPECT_NEAR(1.0 - v.size() / static_cast<double>(n), 0.2, 0.012);

  std::mt19937_64 rng(9);
  int missing = 0;
  for (int i = 0; i < n; ++i) missing += measure_pair(m, 3.0, 5, rng).valid ? 0 : 1;
  EXPECT_NEAR(missing / static_cast<double>(n), 0.2, 0.012);  // a pair drops out as a whole
}

TEST(Ranging, BeyondMaxRangeNothingIsMeasured) {
  RangingModel m;
  m.max_range = 10.0;
  std::mt19937_64 rng(1);
  EXPECT_FALSE(sample_range(m, 10.5, rng).has_value());
  EXPECT_FALSE(measure_pair(m, 10.5, 5, rng).valid);
  EXPECT_TRUE(sample_range(m, 9.5, rng).has_value());
}

TEST(Ranging, NeverNegative) {
  RangingModel m;
  m.offset = -0.3;
  m.sigma = 0.1;
  for (double x : samples(m, 0.1, 5000, 2)) ASSERT_GE(x, 0.0);
}

TEST(Ranging, PairReportsMeanAndPopulationStddev) {
  RangingModel m;
  m.sigma = 0.05;
  m.offset = 0.2;
  m.quantum = 0.0;
  std::mt19937_64 rng(17);
  const int n = 20000, k = 5;
  double mean_sum = 0.0, var_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const PairStats p = measure_pair(m, 6.0, k, rng);
    ASSERT_TRUE(p.valid);
    ASSERT_EQ(p.samples, k);
    mean_sum += p.mean;
    var_sum += p.sd * p.sd;
  }
  EXPECT_NEAR(mean_sum / n, 6.2, 4.0 * 0.05 / std::sqrt(n * k));
  // Population variance of k samples has expectation sigma^2 (k-1)/k (0.8 sigma^2 for k=5,
  // against sigma^2 for the sample variance).
  EXPECT_NEAR(var_sum / n, 0.05 * 0.05 * (k - 1) / k, 0.03 * 0.05 * 0.05);
}

TEST(Ranging, PairNlosShiftsTheWholePair) {
  RangingModel m;
  m.sigma = 0.0;
  m.quantum = 0.0;
  m.nlos_probability = 1.0;
  m.nlos_min = 0.5;
  m.nlos_max = 0.5;
  std::mt19937_64 rng(4);
  const PairStats p = measure_pair(m, 2.0, 5, rng);
  EXPECT_NEAR(p.mean, 2.5, 1e-12);
  EXPECT_NEAR(p.sd, 0.0, 1e-12);
}

TEST(Ranging, ValidateNamesTheProblem) {
  RangingModel m;
  EXPECT_EQ(validate(m), "");
  m.sigma = -1;
  EXPECT_NE(validate(m).find("sigma"), std::string::npos);
  m = RangingModel{};
  m.nlos_min = -0.1;
  EXPECT_NE(validate(m).find("nlos_min"), std::string::npos);
  m = RangingModel{};
  m.dropout_probability = 1.5;
  EXPECT_NE(validate(m).find("dropout_probability"), std::string::npos);
  m = RangingModel{};
  m.nlos_max = 0.1;
  EXPECT_NE(validate(m).find("nlos_max"), std::string::npos);
}

}  // namespace
}  // namespace uwb::sim
