// Test and benchmark support: anchor layouts and simulated DWM1001-style ranging rounds.
// Each direction i->j of a pair is its own burst of `samples` ranges with N(0, sigma) noise;
// the round reports their mean and their sample SD (n-1), like the bridge does.
#pragma once

#include "uwb/calibration/crlb.hpp"
#include "uwb/calibration/map_frame.hpp"
#include "uwb/calibration/types.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

namespace uwb::calibration::sim {

struct NoiseModel {
  double sigma_m = 0.05;        // per range measurement
  int samples = 5;              // per direction of a pair
  double nlos_fraction = 0.0;   // share of pairs that are NLOS (both directions of the pair)
  bool nlos_exact = false;      // true: exactly round(fraction * pairs) NLOS pairs a round;
                                // false: each pair NLOS with probability fraction
  double nlos_min_m = 0.3;      // NLOS excess ~ U(min, max), always positive
  double nlos_max_m = 3.0;
  double bias_m = 0.0;          // site offset added to every range
  bool both_directions = true;
};

inline std::vector<AnchorSpec> anchor_specs(std::size_t n, std::uint16_t first_id = 1) {
  std::vector<AnchorSpec> a(n);
  for (std::size_t i = 0; i < n; ++i) a[i].id = static_cast<std::uint16_t>(first_id + i);
  return a;
}

// 4: corners of the square; 8: corners and edge midpoints; k*k: a k x k grid; in a
// side x side square, anchor order going round so anchor 2 is well off the line 0-1.
inline std::vector<Eigen::Vector3d> square_layout(int n, double side) {
  std::vector<Eigen::Vector3d> p;
  if (n == 4) {
    p = {{0, 0, 0}, {side, 0, 0}, {side, side, 0}, {0, side, 0}};
  } else if (n == 8) {
    const double h = side / 2;
    p = {{0, 0, 0}, {side, 0, 0}, {side, side, 0}, {0, side, 0},
         {h, 0, 0}, {side, h, 0}, {h, side, 0}, {0, h, 0}};
  } else if (const int k = static_cast<int>(std::lround(std::sqrt(n))); k * k != n) {
    for (int i = 0; i < n; ++i) {  // evenly round the perimeter
      const double t = 4.0 * side * i / n;
      const int edge = static_cast<int>(t / side);
      const double f = t - edge * side;
      const Eigen::Vector3d corner[4] = {{0, 0, 0}, {side, 0, 0}, {side, side, 0}, {0, side, 0}};
      const Eigen::Vector3d dir[4] = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
      p.push_back(corner[edge] + f * dir[edge]);
    }
  } else {
    const double step = side / (k - 1);
    p = {{0, 0, 0}, {side, 0, 0}, {side, side, 0}};
    for (int r = 0; r < k; ++r)
      for (int c = 0; c < k; ++c) {
        const bool corner = (r == 0 && (c == 0 || c == k - 1)) || (r == k - 1 && c == k - 1);
        if (!corner) p.emplace_back(c * step, r * step, 0.0);
      }
  }
  return p;
}

// Uniform in a side x side square, at least min_sep apart, anchor 2 at least min_off_line from
// the line through anchors 0 and 1 (closer, the contract's "anchor 2 at +y" is itself ambiguous),
// and not nearly collinear (RMS distance from the best-fit line at least min_off_line / 2).
// With z_max > 0, min_off_plane keeps anchor 3 that far from the plane of anchors 0-2 (3-D rule).
template <class Rng>
std::vector<Eigen::Vector3d> random_layout(int n, double side, Rng& rng, double min_sep = 2.0,
                                           double min_off_line = 2.0, double z_max = 0.0,
                                           double min_off_plane = 0.0) {
  std::uniform_real_distribution<double> u(0.0, side), uz(0.0, z_max);
  for (;;) {
    std::vector<Eigen::Vector3d> p;
    int tries = 0;
    while (static_cast<int>(p.size()) < n && tries < 10000) {
      ++tries;
      Eigen::Vector3d c(u(rng), u(rng), z_max > 0 ? uz(rng) : 0.0);
      bool ok = true;
      for (const auto& q : p) ok = ok && (q - c).norm() >= min_sep;
      if (ok) p.push_back(c);
    }
    if (static_cast<int>(p.size()) < n) continue;
    const Eigen::Vector2d a = p[0].head<2>(), b = p[1].head<2>(), c = p[2].head<2>();
    const Eigen::Vector2d ab = (b - a).normalized();
    const double off = std::abs(ab.x() * (c - a).y() - ab.y() * (c - a).x());
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& q : p) mean += q.head<2>();
    mean /= n;
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& q : p) scatter += (q.head<2>() - mean) * (q.head<2>() - mean).transpose();
    const double tr = scatter.trace(), det = scatter.determinant();
    const double lambda_min = 0.5 * (tr - std::sqrt(std::max(tr * tr - 4.0 * det, 0.0)));
    const double extent = std::sqrt(std::max(lambda_min, 0.0) / n);
    double off_plane = 1e9;
    if (min_off_plane > 0.0 && n > 3) {
      const Eigen::Vector3d normal = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
      off_plane = std::abs(normal.dot(p[3] - p[0]));
    }
    if (off >= min_off_line && extent >= 0.5 * min_off_line && off_plane >= min_off_plane) return p;
  }
}

struct Round {
  std::vector<PairRange> ranges;
  std::vector<std::pair<std::uint16_t, std::uint16_t>> nlos_pairs;
};

template <class Rng>
Round simulate_round(const std::vector<AnchorSpec>& anchors, const std::vector<Eigen::Vector3d>& truth,
                     const NoiseModel& noise, Rng& rng) {
  Round out;
  std::normal_distribution<double> gauss(0.0, noise.sigma_m);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::size_t pairs = anchors.size() * (anchors.size() - 1) / 2;
  std::vector<char> nlos(pairs, 0);
  if (noise.nlos_exact) {
    const auto k = static_cast<std::size_t>(std::lround(noise.nlos_fraction * static_cast<double>(pairs)));
    for (std::size_t m = 0; m < k && m < pairs; ++m) nlos[m] = 1;
    std::shuffle(nlos.begin(), nlos.end(), rng);
  } else if (noise.nlos_fraction > 0.0) {
    for (auto& x : nlos) x = unit(rng) < noise.nlos_fraction;
  }
  std::size_t pair_index = 0;
  for (std::size_t i = 0; i < anchors.size(); ++i)
    for (std::size_t j = i + 1; j < anchors.size(); ++j) {
      const double d = (truth[i] - truth[j]).norm();
      double excess = 0.0;
      if (nlos[pair_index++]) {
        excess = noise.nlos_min_m + (noise.nlos_max_m - noise.nlos_min_m) * unit(rng);
        out.nlos_pairs.emplace_back(anchors[i].id, anchors[j].id);
      }
      for (int dir = 0; dir < (noise.both_directions ? 2 : 1); ++dir) {
        double sum = 0.0, sum2 = 0.0;
        for (int s = 0; s < noise.samples; ++s) {
          const double x = d + noise.bias_m + excess + gauss(rng);
          sum += x;
          sum2 += x * x;
        }
        const double n = noise.samples;
        const double mean = sum / n;
        const double var = noise.samples > 1 ? std::max(sum2 - n * mean * mean, 0.0) / (n - 1.0) : 0.0;
        PairRange r;
        r.from = dir == 0 ? anchors[i].id : anchors[j].id;
        r.to = dir == 0 ? anchors[j].id : anchors[i].id;
        r.distance_m = mean;
        r.stddev_m = std::sqrt(var);
        r.samples = static_cast<std::uint32_t>(noise.samples);
        out.ranges.push_back(r);
      }
    }
  return out;
}

// The true sigma of every reported range of simulate_round (outlier-free), for crlb().
inline std::vector<RangeSigma> round_sigmas(const std::vector<AnchorSpec>& anchors, const NoiseModel& noise) {
  std::vector<RangeSigma> out;
  const double s = noise.sigma_m / std::sqrt(static_cast<double>(noise.samples));
  for (std::size_t i = 0; i < anchors.size(); ++i)
    for (std::size_t j = i + 1; j < anchors.size(); ++j) {
      out.push_back({anchors[i].id, anchors[j].id, s});
      if (noise.both_directions) out.push_back({anchors[j].id, anchors[i].id, s});
    }
  return out;
}

// Summed squared position error of a result against truth already in the map frame.
inline double squared_error(const Result& r, const std::vector<Eigen::Vector3d>& truth_in_frame) {
  double e = 0.0;
  for (std::size_t i = 0; i < truth_in_frame.size(); ++i) e += (r.anchors[i].position - truth_in_frame[i]).squaredNorm();
  return e;
}

}  // namespace uwb::calibration::sim
