// Pre-generated noisy range sets for the localizer benchmarks (fixed seed, tags inside the room),
// cycled through so that the branch predictor cannot learn one input.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <random>
#include <vector>

#include "uwb/localization/types.hpp"

namespace uwb::localization::bench {

constexpr double kSigma = 0.05;
constexpr double kTagHeight = 1.0;
constexpr std::size_t kSets = 1024;

inline std::vector<Eigen::Vector3d> bench_anchors(int count, int dimensions) {
  std::vector<Eigen::Vector3d> anchors;
  const double side = 10.0;
  for (int i = 0; i < count; ++i) {
    // Anchors around the perimeter of a 10 m square, heights alternating in 3-D.
    const double t = 4.0 * i / count;
    const int edge = static_cast<int>(t);
    const double f = t - edge;
    Eigen::Vector2d xy;
    switch (edge) {
      case 0:
        xy = {f * side, 0.0};
        break;
      case 1:
        xy = {side, f * side};
        break;
      case 2:
        xy = {side - f * side, side};
        break;
      default:
        xy = {0.0, side - f * side};
        break;
    }
    const double z = dimensions == 3 ? (i % 2 == 0 ? 0.5 : 3.0) : 2.5;
    anchors.emplace_back(xy.x(), xy.y(), z);
  }
  return anchors;
}

struct BenchSet {
  Eigen::Vector3d tag;
  std::vector<AnchorRange> ranges;
};

// outlier_m > 0: one range per set (a random one) gets +outlier_m. anchor_stddev_m > 0: every
// anchor carries an isotropic covariance of that size (as a calibrated map does).
inline std::vector<BenchSet> bench_sets(int count, int dimensions, double outlier_m = 0.0,
                                        double anchor_stddev_m = 0.0) {
  const auto anchors = bench_anchors(count, dimensions);
  std::mt19937_64 rng(42u + 7u * count + dimensions);
  std::uniform_real_distribution<double> coordinate(1.0, 9.0);
  std::uniform_real_distribution<double> height(0.8, 2.2);
  std::normal_distribution<double> noise(0.0, kSigma);
  std::uniform_int_distribution<int> pick(0, count - 1);
  std::vector<BenchSet> sets(kSets);
  for (BenchSet& s : sets) {
    s.tag = {coordinate(rng), coordinate(rng), dimensions == 3 ? height(rng) : kTagHeight};
    const int bad = pick(rng);
    for (int i = 0; i < count; ++i) {
      AnchorRange r;
      r.anchor_id = static_cast<std::uint16_t>(i + 1);
      r.anchor_position = anchors[i];
      r.distance_m = (s.tag - anchors[i]).norm() + noise(rng) + (i == bad ? outlier_m : 0.0);
      r.stddev_m = kSigma;
      r.anchor_covariance = Eigen::Matrix3d::Identity() * anchor_stddev_m * anchor_stddev_m;
      s.ranges.push_back(r);
    }
  }
  return sets;
}

}  // namespace uwb::localization::bench
