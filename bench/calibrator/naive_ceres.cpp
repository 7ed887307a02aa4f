#include "naive_ceres.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <map>

namespace uwb::bench {
namespace {

struct RangeResidual {
  explicit RangeResidual(double d) : d_(d) {}
  template <class T>
  bool operator()(const T* a, const T* b, T* r) const {
    const T dx = a[0] - b[0], dy = a[1] - b[1];
    r[0] = T(d_) - ceres::sqrt(dx * dx + dy * dy);
    return true;
  }
  double d_;
};

}  // namespace

std::vector<Eigen::Vector2d> naive_ceres_calibrate(const std::vector<calibration::AnchorSpec>& anchors,
                                                   const std::vector<calibration::PairRange>& ranges) {
  std::map<std::uint16_t, std::size_t> index;
  for (std::size_t i = 0; i < anchors.size(); ++i) index[anchors[i].id] = i;
  const std::size_t n = anchors.size();
  std::vector<double> d(n * n, 0.0);
  std::vector<int> c(n * n, 0);
  for (const auto& r : ranges) {
    const std::size_t i = index.at(r.from), j = index.at(r.to);
    d[i * n + j] += r.distance_m;
    d[j * n + i] += r.distance_m;
    ++c[i * n + j];
    ++c[j * n + i];
  }
  auto dist = [&](std::size_t i, std::size_t j) { return c[i * n + j] ? d[i * n + j] / c[i * n + j] : 0.0; };
  std::vector<Eigen::Vector2d> p(n, Eigen::Vector2d::Zero());
  const double d01 = dist(0, 1);
  p[1] = {d01, 0.0};
  for (std::size_t k = 2; k < n; ++k) {
    const double a = dist(0, k), b = dist(1, k);
    const double x = (a * a - b * b + d01 * d01) / (2.0 * d01);
    p[k] = {x, std::sqrt(std::max(a * a - x * x, 0.0))};
  }
  ceres::Problem problem;
  for (const auto& r : ranges) {
    const std::size_t i = index.at(r.from), j = index.at(r.to);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RangeResidual, 1, 2, 2>(new RangeResidual(r.distance_m)),
                             nullptr, p[i].data(), p[j].data());
  }
  problem.SetParameterBlockConstant(p[0].data());
  problem.SetManifold(p[1].data(), new ceres::SubsetManifold(2, {1}));
  ceres::Solver::Options options;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return p;
}

}  // namespace uwb::bench
