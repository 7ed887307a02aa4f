#include "map_adjustment.hpp"

#include <ceres/ceres.h>
#include <Eigen/Cholesky>

#include <array>
#include <cmath>
#include <map>
#include <memory>

namespace uwb::calibration::detail {
namespace {

// The prior as whitened residuals R (theta - mean), R = L^-1 with cov = L L^T, so that the cost
// 1/2 |R (theta - mean)|^2 is the Gaussian's negative log-density. Its parameter blocks are the
// position blocks of the anchors with free coordinates (3 each; held coordinates get zero
// columns), then every anchor's offset (1 each).
class GaussianPrior final : public ceres::CostFunction {
 public:
  GaussianPrior(const MapBelief& belief, Eigen::MatrixXd whitening)
      : belief_(belief), r_(std::move(whitening)), mean_(belief.mean()) {
    set_num_residuals(belief.size());
    block_of_.assign(belief.anchors.size(), 0);
    for (std::size_t i = 0; i < belief.anchors.size(); ++i)
      if (belief.layout.any_free(i)) {
        mutable_parameter_block_sizes()->push_back(3);
        block_of_[i] = position_blocks_.size();
        position_blocks_.push_back(i);
      }
    for (std::size_t i = 0; i < belief.anchors.size(); ++i) mutable_parameter_block_sizes()->push_back(1);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const ThetaLayout& l = belief_.layout;
    const double* const* offsets = parameters + position_blocks_.size();
    const Eigen::VectorXd theta = l.pack([&](std::size_t i, int k) { return parameters[block_of_[i]][k]; },
                                         [&](std::size_t i) { return offsets[i][0]; });
    Eigen::Map<Eigen::VectorXd>(residuals, l.size()) = r_ * (theta - mean_);
    if (jacobians) fill_jacobians(jacobians);
    return true;
  }

 private:
  void fill_jacobians(double** jacobians) const {
    const ThetaLayout& l = belief_.layout;
    const int m = l.size();
    std::size_t block = 0;
    for (std::size_t i : position_blocks_) {
      if (double* j = jacobians[block++]) {
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> jac(j, m, 3);
        for (int k = 0; k < 3; ++k) {
          if (l.at(i, k) >= 0) jac.col(k) = r_.col(l.at(i, k));
          else jac.col(k).setZero();
        }
      }
    }
    for (std::size_t i = 0; i < l.anchors(); ++i)
      if (double* j = jacobians[block + i]) Eigen::Map<Eigen::VectorXd>(j, m) = r_.col(l.offset(i));
  }

  const MapBelief& belief_;
  Eigen::MatrixXd r_;
  Eigen::VectorXd mean_;
  std::vector<std::size_t> position_blocks_;  // the anchors with a position block, in block order
  std::vector<std::size_t> block_of_;         // per anchor: its position block (when it has one)
};

template <typename T>
T distance(const T* a, const T* b) {
  const T dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return ceres::sqrt(dx * dx + dy * dy + dz * dz + T(1e-12));
}

// A tag's range to an anchor: (d - |x - p| - o - b) / sigma.
struct TagRangeCost {
  double d, inv_sigma;
  template <typename T>
  bool operator()(const T* x, const T* p, const T* o, const T* b, T* r) const {
    r[0] = (T(d) - distance(x, p) - o[0] - b[0]) * T(inv_sigma);
    return true;
  }
};

// An inter-anchor range: (d - |p_i - p_j| - o_i - o_j) / sigma.
struct PairRangeCost {
  double d, inv_sigma;
  template <typename T>
  bool operator()(const T* pi, const T* pj, const T* oi, const T* oj, T* r) const {
    r[0] = (T(d) - distance(pi, pj) - oi[0] - oj[0]) * T(inv_sigma);
    return true;
  }
};

struct HeightPriorCost {
  double h, inv_sigma;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = (x[2] - T(h)) * T(inv_sigma);
    return true;
  }
};

// The parameters of one adjustment, laid out for Ceres.
struct Parameters {
  std::vector<std::array<double, 3>> position;  // per anchor
  std::vector<double> offset;                   // per anchor
  std::map<std::uint16_t, double> tag_offset;
  std::vector<std::array<double, 3>> tag;       // per update
};

Parameters initial(const MapBelief& b, const std::vector<WindowUpdate>& updates) {
  Parameters p;
  for (std::size_t i = 0; i < b.anchors.size(); ++i) {
    const Eigen::Vector3d& q = b.anchors[i].position;
    p.position.push_back({q.x(), q.y(), q.z()});
    p.offset.push_back(b.offset(static_cast<Eigen::Index>(i)));
  }
  std::map<std::uint16_t, std::pair<double, int>> sums;
  for (const WindowUpdate& u : updates) {
    p.tag.push_back({u.start.x(), u.start.y(), u.start.z()});
    auto& s = sums[u.tag];
    s.first += u.offset_start_m;
    ++s.second;
  }
  for (const auto& [tag, s] : sums) p.tag_offset[tag] = s.first / s.second;
  return p;
}

void add_anchor_blocks(ceres::Problem& problem, const MapBelief& b, Parameters& p) {
  for (std::size_t i = 0; i < b.anchors.size(); ++i) {
    std::vector<int> held;
    for (int k = 0; k < 3; ++k)
      if (b.layout.at(i, k) < 0) held.push_back(k);
    if (held.size() == 3) {
      problem.AddParameterBlock(p.position[i].data(), 3);
      problem.SetParameterBlockConstant(p.position[i].data());
    } else if (held.empty()) {
      problem.AddParameterBlock(p.position[i].data(), 3);
    } else {
      problem.AddParameterBlock(p.position[i].data(), 3, new ceres::SubsetManifold(3, held));
    }
    problem.AddParameterBlock(&p.offset[i], 1);
  }
}

void add_prior(ceres::Problem& problem, const MapBelief& b, Parameters& p, const Eigen::MatrixXd& whitening) {
  std::vector<double*> blocks;
  for (std::size_t i = 0; i < b.anchors.size(); ++i)
    if (b.layout.any_free(i)) blocks.push_back(p.position[i].data());
  for (double& o : p.offset) blocks.push_back(&o);
  problem.AddResidualBlock(new GaussianPrior(b, whitening), nullptr, blocks);
}

void add_tags(ceres::Problem& problem, const std::vector<WindowUpdate>& updates, const RefinerOptions& o,
              Parameters& p, ceres::ParameterBlockOrdering& ordering) {
  for (std::size_t u = 0; u < updates.size(); ++u) {
    double* x = p.tag[u].data();
    if (o.tag_dimensions == 2) {
      x[2] = o.tag_height_m;
      problem.AddParameterBlock(x, 3, new ceres::SubsetManifold(3, {2}));
    } else if (o.tag_height_sigma_m > 0.0) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<HeightPriorCost, 1, 3>(
                                   new HeightPriorCost{o.tag_height_m, 1.0 / o.tag_height_sigma_m}),
                               nullptr, x);
    }
    double* b = &p.tag_offset[updates[u].tag];
    for (const WindowRange& r : updates[u].ranges) {
      const auto a = static_cast<std::size_t>(r.anchor);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<TagRangeCost, 1, 3, 3, 1, 1>(
                                   new TagRangeCost{r.distance_m, 1.0 / r.sigma_m}),
                               new ceres::CauchyLoss(o.loss_scale), x, p.position[a].data(), &p.offset[a], b);
    }
    ordering.AddElementToGroup(x, 0);
  }
}

void add_pairs(ceres::Problem& problem, const std::vector<WindowPair>& pairs, const RefinerOptions& o, Parameters& p) {
  for (const WindowPair& w : pairs) {
    const auto i = static_cast<std::size_t>(w.i), j = static_cast<std::size_t>(w.j);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PairRangeCost, 1, 3, 3, 1, 1>(
                                 new PairRangeCost{w.distance_m, 1.0 / w.sigma_m}),
                             new ceres::CauchyLoss(o.loss_scale), p.position[i].data(), p.position[j].data(),
                             &p.offset[i], &p.offset[j]);
  }
}

// The marginal covariance over theta, in theta's order (the tangent spaces of the free blocks).
bool marginal(ceres::Problem& problem, const MapBelief& b, Parameters& p, Eigen::MatrixXd& cov) {
  std::vector<const double*> blocks;
  for (std::size_t i = 0; i < b.anchors.size(); ++i)
    if (b.layout.any_free(i)) blocks.push_back(p.position[i].data());
  for (const double& o : p.offset) blocks.push_back(&o);
  ceres::Covariance::Options co;
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  if (!covariance.Compute(blocks, &problem)) return false;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(b.size(), b.size());
  if (!covariance.GetCovarianceMatrixInTangentSpace(blocks, c.data())) return false;
  cov = 0.5 * (c + c.transpose());
  return cov.allFinite();
}

Eigen::VectorXd theta_of(const MapBelief& b, const Parameters& p) {
  return b.layout.pack([&](std::size_t i, int k) { return p.position[i][static_cast<std::size_t>(k)]; },
                       [&](std::size_t i) { return p.offset[i]; });
}

void residual_stats(const std::vector<WindowUpdate>& updates, const std::vector<WindowPair>& pairs,
                    const Parameters& p, const RefinerOptions& o, AdjustmentReport& report) {
  double ss = 0.0;
  std::size_t kept = 0;
  const auto take = [&](double r_m, double sigma) {
    ++report.ranges;
    if (std::fabs(r_m / sigma) > o.loss_scale) {
      ++report.discounted;
      return;
    }
    ss += r_m * r_m;
    ++kept;
  };
  for (std::size_t u = 0; u < updates.size(); ++u)
    for (const WindowRange& r : updates[u].ranges) {
      const auto a = static_cast<std::size_t>(r.anchor);
      take(r.distance_m - distance(p.tag[u].data(), p.position[a].data()) - p.offset[a] -
               p.tag_offset.at(updates[u].tag), r.sigma_m);
    }
  for (const WindowPair& w : pairs) {
    const auto i = static_cast<std::size_t>(w.i), j = static_cast<std::size_t>(w.j);
    take(w.distance_m - distance(p.position[i].data(), p.position[j].data()) - p.offset[i] - p.offset[j], w.sigma_m);
  }
  report.residual_rms_m = kept ? std::sqrt(ss / static_cast<double>(kept)) : 0.0;
}

}  // namespace

AdjustmentReport adjust(MapBelief& belief, const std::vector<WindowUpdate>& updates,
                        const std::vector<WindowPair>& pairs, const RefinerOptions& options) {
  AdjustmentReport report;
  const Eigen::LLT<Eigen::MatrixXd> llt(belief.cov + 1e-12 * Eigen::MatrixXd::Identity(belief.size(), belief.size()));
  if (llt.info() != Eigen::Success) {
    report.reason = "the map's covariance is not positive definite";
    return report;
  }
  const Eigen::MatrixXd whitening =
      llt.matrixL().solve(Eigen::MatrixXd::Identity(belief.size(), belief.size()));
  Parameters p = initial(belief, updates);
  ceres::Problem problem;
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  add_anchor_blocks(problem, belief, p);
  add_prior(problem, belief, p, whitening);
  add_tags(problem, updates, options, p, *ordering);
  add_pairs(problem, pairs, options, p);
  for (auto& [tag, b] : p.tag_offset) ordering->AddElementToGroup(&b, 1);
  for (std::size_t i = 0; i < belief.anchors.size(); ++i) {
    ordering->AddElementToGroup(p.position[i].data(), 1);
    ordering->AddElementToGroup(&p.offset[i], 1);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = updates.empty() ? ceres::DENSE_QR : ceres::DENSE_SCHUR;
  if (!updates.empty()) so.linear_solver_ordering = ordering;
  so.max_num_iterations = options.max_iterations;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    report.reason = "the adjustment failed: " + summary.message;
    return report;
  }
  Eigen::MatrixXd cov;
  if (!marginal(problem, belief, p, cov)) {
    report.reason = "the adjustment's covariance is not determined (too little geometry)";
    return report;
  }
  belief.set_mean(theta_of(belief, p));
  belief.cov = cov;
  residual_stats(updates, pairs, p, options, report);
  report.ok = true;
  return report;
}

}  // namespace uwb::calibration::detail
