// Reference fixes with Ceres for comparison: a naive ceres::Problem with autodiff and default
// Solver::Options, and ceres::TinySolver with autodiff over fixed sizes; both start at the anchor
// centroid. Benchmarks only: the library itself does not depend on Ceres.
#pragma once

#include <ceres/ceres.h>
#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>

#include <vector>

#include "uwb/localization/types.hpp"

namespace uwb::localization::bench {

// Residual of one range, over the D free coordinates (2-D: z = height fixed).
template <int D>
struct RangeResidual {
  Eigen::Vector3d anchor;
  double distance;
  double inverse_sigma;
  double height;
  template <typename T>
  bool operator()(const T* p, T* residual) const {
    const T dx = p[0] - anchor.x();
    const T dy = p[1] - anchor.y();
    T dz;
    if constexpr (D == 3) {
      dz = p[2] - anchor.z();
    } else {
      dz = T(height - anchor.z());
    }
    residual[0] = (ceres::sqrt(dx * dx + dy * dy + dz * dz) - distance) * inverse_sigma;
    return true;
  }
};

inline Eigen::Vector3d centroid(const std::vector<AnchorRange>& ranges) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& r : ranges) c += r.anchor_position;
  return c / static_cast<double>(ranges.size());
}

template <int D>
Eigen::Vector3d ceres_naive_fix(const std::vector<AnchorRange>& ranges, double height) {
  const Eigen::Vector3d c = centroid(ranges);
  double p[3] = {c.x(), c.y(), D == 3 ? c.z() : height};
  ceres::Problem problem;
  for (const auto& r : ranges) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<RangeResidual<D>, 1, D>(
            new RangeResidual<D>{r.anchor_position, r.distance_m, 1.0 / r.stddev_m, height}),
        nullptr, p);
  }
  ceres::Solver::Options options;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return {p[0], p[1], p[2]};
}

// All N residuals in one functor, as TinySolverAutoDiffFunction wants.
template <int D, int N>
struct AllRanges {
  using Scalar = double;
  enum { NUM_RESIDUALS = N, NUM_PARAMETERS = D };
  const std::vector<AnchorRange>* ranges;
  double height;
  template <typename T>
  bool operator()(const T* p, T* residuals) const {
    for (int i = 0; i < N; ++i) {
      const AnchorRange& r = (*ranges)[i];
      RangeResidual<D>{r.anchor_position, r.distance_m, 1.0 / r.stddev_m, height}(p, residuals + i);
    }
    return true;
  }
};

template <int D, int N>
Eigen::Vector3d tiny_solver_fix(const std::vector<AnchorRange>& ranges, double height) {
  using Functor = AllRanges<D, N>;
  const Functor functor{&ranges, height};
  ceres::TinySolverAutoDiffFunction<Functor, N, D> function(functor);
  ceres::TinySolver<ceres::TinySolverAutoDiffFunction<Functor, N, D>> solver;
  const Eigen::Vector3d c = centroid(ranges);
  Eigen::Matrix<double, D, 1> x = c.head<D>();
  solver.Solve(function, &x);
  Eigen::Vector3d p(c.x(), c.y(), height);
  p.head<D>() = x;
  return p;
}

}  // namespace uwb::localization::bench
