// The dwm1001 ranging model (sim/include/uwb/sim/dwm1001.hpp): per-device offsets, the per-pair
// systematic error and its NLOS tail, truncation and sample noise. Seeded Monte Carlo; every
// bound below fails for a model that drops or misplaces the term it checks.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "uwb/sim/dwm1001.hpp"
#include "uwb/sim/pair_errors.hpp"
#include "uwb/sim/world.hpp"

namespace uwb::sim {
namespace {

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double sd_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// Four anchors (a 8 x 6 m rectangle) standing still, or random-walking with `step_sigma`.
WorldConfig square_world(uint64_t seed, const RangingModel& model, double step_sigma = 0.0) {
  WorldConfig c;
  c.seed = seed;
  c.area.min = Eigen::Vector3d(-50, -50, 0);
  c.area.max = Eigen::Vector3d(60, 60, 2);
  const Eigen::Vector3d corners[4] = {{0, 0, 0.3}, {8, 0, 0.3}, {8, 6, 0.3}, {0, 6, 0.3}};
  for (int i = 0; i < 4; ++i) {
    EntityConfig a;
    a.id = static_cast<uint16_t>(i + 1);
    a.position = corners[i];
    if (step_sigma > 0.0) {
      a.motion.kind = MotionKind::RandomWalk;
      a.motion.noise = step_sigma;
      a.motion.max_step = 0.0;
    }
    c.anchors.push_back(a);
  }
  c.anchor_ranging = model;
  return c;
}

// The model without sample noise and truncation: a round's mean is then exactly d + link error.
RangingModel exact(RangingModel m) {
  m.sigma = 0.0;
  m.quantum = 0.0;
  return m;
}

TEST(Dwm1001, DeviceOffsetsFollowTheConfiguredMeanAndSpread) {
  const RangingModel m = dwm1001_tiers_model();
  std::vector<double> offsets;
  for (uint64_t seed = 1; seed <= 1500; ++seed) {
    const World w(square_world(seed, m));
    for (std::size_t i = 0; i < w.anchor_count(); ++i) offsets.push_back(w.anchor_device_offset(i));
  }
  const double n = static_cast<double>(offsets.size());
  EXPECT_NEAR(mean_of(offsets), 0.19, 4.0 * 0.055 / std::sqrt(n));
  EXPECT_NEAR(sd_of(offsets), 0.055, 0.055 * 4.0 / std::sqrt(2.0 * n));
  // Per run: different seeds give different offsets; one seed the same ones.
  EXPECT_NE(World(square_world(1, m)).anchor_device_offset(0), World(square_world(2, m)).anchor_device_offset(0));
  EXPECT_EQ(World(square_world(3, m)).anchor_device_offset(2), World(square_world(3, m)).anchor_device_offset(2));
}

TEST(Dwm1001, ARangeCarriesBothDevicesOffsetsAndThePairError) {
  World w(square_world(5, exact(dwm1001_tiers_model())));
  const RangingRound r = w.anchor_round(3);
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 4; ++j) {
      if (i == j) continue;
      const double expect = w.true_anchor_distance(i, j) + w.anchor_device_offset(i) +
                            w.anchor_device_offset(j) + w.anchor_pair_error(i, j);
      ASSERT_TRUE(r.at(i, j).valid);
      EXPECT_NEAR(r.at(i, j).mean, expect, 1e-9) << i << "->" << j;
      EXPECT_NEAR(r.at(i, j).mean, r.at(j, i).mean, 1e-9);  // one error per unordered pair
    }
  // Tags: the tag's and the anchor's offsets of the tag ranging model, with the anchor's own
  // standard score (its hardware), so both offsets of one anchor lie on the same side.
  WorldConfig c = square_world(5, exact(dwm1001_tiers_model()));
  c.tag_ranging = exact(dwm1001_pans_model());
  c.tag_ranging.pair_sigma = 0.0;
  c.tag_ranging.pair_nlos_fraction = c.tag_ranging.pair_far_nlos_fraction = 0.0;
  c.tags.push_back({0x1A01, Eigen::Vector3d(3, 2, 1), {}});
  World wt(c);
  for (const TagRange& t : wt.tag_ranges(0)) {
    const double expect = wt.true_tag_distance(0, t.anchor_index) + wt.tag_device_offset(0) +
                          wt.anchor_device_offset_in_tag_ranging(t.anchor_index);
    EXPECT_NEAR(t.distance, expect, 1e-9);
    const double z_rounds = (wt.anchor_device_offset(t.anchor_index) - 0.19) / 0.055;
    const double z_tags = (wt.anchor_device_offset_in_tag_ranging(t.anchor_index) - 0.088) / 0.06;
    EXPECT_NEAR(z_rounds, z_tags, 1e-9);
  }
}

TEST(Dwm1001, ThePairErrorHoldsWhileTheGeometryHolds) {
  World w(square_world(9, exact(dwm1001_tiers_model())));
  const RangingRound first = w.anchor_round(5);
  for (int k = 0; k < 50; ++k) {
    w.step();  // static anchors: the world steps, the geometry holds
    const RangingRound again = w.anchor_round(5);
    for (std::size_t p = 0; p < first.pairs.size(); ++p) {
      if (first.pairs[p].valid) {
        ASSERT_EQ(again.pairs[p].mean, first.pairs[p].mean) << "pair " << p;
      }
    }
  }
}

TEST(Dwm1001, ThePairErrorChangesAsRobotsMove) {
  RangingModel m = exact(dwm1001_tiers_model());
  m.pair_nlos_fraction = m.pair_far_nlos_fraction = 0.0;
  World w(square_world(10, m, 0.3));  // 0.3 m per axis and step: ~0.6 m of relative motion
  std::vector<double> before, after;
  for (int k = 0; k < 400; ++k) {
    w.anchor_round(1);
    const double e0 = w.anchor_pair_error(0, 1);
    w.step();
    w.anchor_round(1);
    before.push_back(e0);
    after.push_back(w.anchor_pair_error(0, 1));
  }
  int changed = 0;
  for (std::size_t k = 0; k < before.size(); ++k) changed += before[k] != after[k];
  EXPECT_EQ(changed, static_cast<int>(before.size()));
  EXPECT_NEAR(sd_of(after), 0.07, 0.012);  // stationary: the pair's SD stays pair_sigma
}

// PairErrors directly: the AR(1)'s correlation after a move of the pair's relative position,
// a turn (the same distance, another bearing) included.
double correlation_after(const Eigen::Vector3d& from, const Eigen::Vector3d& to, int pairs) {
  RangingModel m = dwm1001_tiers_model();
  m.pair_nlos_fraction = m.pair_far_nlos_fraction = 0.0;
  PairErrors e(m, static_cast<std::size_t>(pairs), 77);
  std::vector<double> a, b;
  for (int p = 0; p < pairs; ++p) a.push_back(e.measure(static_cast<std::size_t>(p), from));
  for (int p = 0; p < pairs; ++p) b.push_back(e.measure(static_cast<std::size_t>(p), to));
  const double ma = mean_of(a), mb = mean_of(b);
  double sab = 0.0;
  for (int p = 0; p < pairs; ++p) sab += (a[p] - ma) * (b[p] - mb);
  return sab / static_cast<double>(pairs - 1) / (sd_of(a) * sd_of(b));
}

TEST(Dwm1001, PairErrorsDecorrelateWithTheChangeOfRelativePosition) {
  const int n = 20000;
  const Eigen::Vector3d r(5, 0, 0);
  EXPECT_NEAR(correlation_after(r, r + Eigen::Vector3d(0.05, 0, 0), n), std::exp(-0.1), 0.03);
  EXPECT_NEAR(correlation_after(r, r + Eigen::Vector3d(0.5, 0, 0), n), std::exp(-1.0), 0.03);
  EXPECT_NEAR(correlation_after(r, r + Eigen::Vector3d(5.0, 0, 0), n), 0.0, 0.03);
  // A turn at constant distance: 5 m at +0.1 rad moves r by ~0.5 m.
  const Eigen::Vector3d turned(5 * std::cos(0.1), 5 * std::sin(0.1), 0);
  EXPECT_NEAR(correlation_after(r, turned, n), std::exp(-(turned - r).norm() / 0.5), 0.03);
}

TEST(Dwm1001, TheNlosTailHasTheConfiguredShareAndSpan) {
  const RangingModel m = dwm1001_tiers_model();
  const int n = 40000;
  PairErrors e(m, n, 123);
  int near = 0, far = 0;
  for (int p = 0; p < n; ++p) {
    e.measure(static_cast<std::size_t>(p), Eigen::Vector3d(4, 0, 0));
    e.measure(static_cast<std::size_t>(p), Eigen::Vector3d(4, 30, 0));  // moved far: redrawn
    const double x = e.nlos_excess(static_cast<std::size_t>(p));
    if (x == 0.0) continue;
    ASSERT_GE(x, 0.15);
    ASSERT_LE(x, 3.0);
    // Near excesses lie in [0.15, 0.7]; far in [0.5, 3]: beyond 0.7 only far ones.
    if (x > 0.7) ++far;
    else ++near;
  }
  // Far excesses in [0.5, 0.7] count as near here: 0.2 / 2.5 of them.
  const double far_share = 0.01 * (1.0 - 0.2 / 2.5), near_share = 0.08 + 0.01 * 0.2 / 2.5;
  EXPECT_NEAR(far / static_cast<double>(n), far_share, 4.0 * std::sqrt(far_share / n));
  EXPECT_NEAR(near / static_cast<double>(n), near_share, 4.0 * std::sqrt(near_share / n));
}

TEST(Dwm1001, RoundsAreTruncatedToCentimetresWithTheirSampleSpread) {
  World w(square_world(21, dwm1001_tiers_model()));
  std::vector<double> sds;
  for (int k = 0; k < 200; ++k) {
    const RangingRound r = w.anchor_round(30);
    for (const PairStats& s : r.pairs) {
      if (!s.valid) continue;
      EXPECT_NEAR(s.mean * 100.0, std::round(s.mean * 100.0), 1e-6);
      EXPECT_NEAR(s.sd * 100.0, std::round(s.sd * 100.0), 1e-6);
      sds.push_back(s.sd);
    }
  }
  std::nth_element(sds.begin(), sds.begin() + static_cast<long>(sds.size() / 2), sds.end());
  const double median = sds[sds.size() / 2];
  // 30 samples of SD 0.025, population SD then truncated to the centimetre: 0.02.
  EXPECT_DOUBLE_EQ(median, 0.02);
}

TEST(Dwm1001, TheSimpleModelIsUnchanged) {
  const RangingModel m;
  EXPECT_FALSE(m.has_pair_errors());
  World w(square_world(4, exact(m)));
  const RangingRound r = w.anchor_round(2);
  EXPECT_NEAR(r.at(0, 1).mean, 8.0, 1e-12);
  EXPECT_EQ(w.anchor_device_offset(1), 0.0);
}

TEST(Dwm1001, TheCorrectedModelLeavesASmallCommonRemainder) {
  const RangingModel raw = dwm1001_tiers_model(), corrected = dwm1001_tiers_corrected_model();
  EXPECT_NEAR(2.0 * raw.device_offset_mean + kTiersRangeCorrection, 2.0 * corrected.device_offset_mean, 1e-12);
  EXPECT_LT(std::abs(2.0 * corrected.device_offset_mean), 0.05);
  EXPECT_EQ(validate(raw), "");
  EXPECT_EQ(validate(dwm1001_pans_model()), "");
}

}  // namespace
}  // namespace uwb::sim
