// Anchor layouts, tag positions and noisy ranges shared by the localizer tests.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "uwb/localization/types.hpp"

namespace uwb::localization::test {

// A room of 10 m x 10 m (16 anchors: 15 m x 15 m). In 3-D the anchor heights alternate between
// 0.5 m and 3.0 m so that z is observable; in 2-D the anchors hang at 2.2-2.8 m and the tag is
// at 1.0 m.
inline std::vector<Eigen::Vector3d> anchor_layout(int count, int dimensions) {
  std::vector<Eigen::Vector2d> xy;
  if (count == 4) {
    xy = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  } else if (count == 5) {
    xy = {{0, 0}, {10, 0}, {10, 10}, {0, 10}, {5, 5}};
  } else if (count == 6) {
    xy = {{0, 0}, {10, 0}, {10, 10}, {0, 10}, {5, 0}, {5, 10}};
  } else if (count == 8) {
    xy = {{0, 0}, {5, 0}, {10, 0}, {10, 5}, {10, 10}, {5, 10}, {0, 10}, {0, 5}};
  } else if (count == 16) {
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) xy.emplace_back(5.0 * i, 5.0 * j);
    }
  }
  std::vector<Eigen::Vector3d> anchors;
  for (std::size_t i = 0; i < xy.size(); ++i) {
    double z = 0.0;
    if (dimensions == 3) {
      z = ((i + i / 4) % 2 == 0) ? 0.5 : 3.0;  // 16: checkerboard; others alternate
    } else {
      z = 2.2 + 0.2 * static_cast<double>(i % 4);
    }
    anchors.emplace_back(xy[i].x(), xy[i].y(), z);
  }
  return anchors;
}

inline double extent_of(int count) { return count == 16 ? 15.0 : 10.0; }

inline std::vector<Eigen::Vector3d> tags_inside(int count, int dimensions) {
  const double s = extent_of(count) / 10.0;
  std::vector<Eigen::Vector3d> tags;
  const double xs[] = {1.5, 3.0, 5.0, 7.0, 8.5};
  const double ys[] = {2.0, 6.5};
  int k = 0;
  for (double x : xs) {
    for (double y : ys) {
      const double z = dimensions == 3 ? 1.0 + 0.25 * (k++ % 4) : 1.0;
      tags.emplace_back(s * x, s * y, z);
    }
  }
  return tags;
}

// Outside the anchors' convex hull, 1.5 m to 4 m beyond it (scaled with the room).
inline std::vector<Eigen::Vector3d> tags_outside(int count, int dimensions) {
  const double s = extent_of(count) / 10.0;
  const double z3[] = {1.0, 1.5, 2.0, 1.2, 0.8};
  std::vector<Eigen::Vector2d> xy = {{-2.0, 5.0},  {12.0, 3.0},  {5.0, -3.0}, {7.0, 13.5},
                                     {-1.5, -1.5}, {11.5, 12.0}, {-4.0, 8.0}, {14.0, 7.0},
                                     {2.0, 12.5},  {8.0, -2.0}};
  std::vector<Eigen::Vector3d> tags;
  for (std::size_t i = 0; i < xy.size(); ++i) {
    tags.emplace_back(s * xy[i].x(), s * xy[i].y(), dimensions == 3 ? z3[i % 5] : 1.0);
  }
  return tags;
}

inline std::vector<AnchorRange> exact_ranges(const std::vector<Eigen::Vector3d>& anchors,
                                             const Eigen::Vector3d& tag, double stddev) {
  std::vector<AnchorRange> ranges;
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    AnchorRange r;
    r.anchor_id = static_cast<std::uint16_t>(100 + i);
    r.anchor_position = anchors[i];
    r.distance_m = (tag - anchors[i]).norm();
    r.stddev_m = stddev;
    ranges.push_back(r);
  }
  return ranges;
}

// Adds N(0, stddev^2) to every distance of `ranges` (in place; ranges hold the true distances).
inline void add_noise(std::vector<AnchorRange>& ranges, const std::vector<double>& truth,
                      double stddev, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, stddev);
  for (std::size_t i = 0; i < ranges.size(); ++i) ranges[i].distance_m = truth[i] + noise(rng);
}

}  // namespace uwb::localization::test
