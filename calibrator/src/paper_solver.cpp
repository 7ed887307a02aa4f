#include "paper_solver.hpp"

#include <ceres/ceres.h>

#include <cmath>

namespace uwb::calibration::detail {
namespace {

// Residual d - |p_i - p_j| with p = origin + basis * q for each anchor that has free coordinates.
class RangeCost final : public ceres::CostFunction {
 public:
  RangeCost(const AnchorParam& a, const AnchorParam& b, double d) : a_(a), b_(b), d_(d) {
    set_num_residuals(1);
    if (a_.nfree) mutable_parameter_block_sizes()->push_back(a_.nfree);
    if (b_.nfree) mutable_parameter_block_sizes()->push_back(b_.nfree);
  }

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    int block = 0;
    Eigen::Vector3d pa = a_.origin, pb = b_.origin;
    const double* qa = a_.nfree ? params[block++] : nullptr;
    const double* qb = b_.nfree ? params[block++] : nullptr;
    for (int k = 0; k < a_.nfree; ++k) pa += a_.basis.col(k) * qa[k];
    for (int k = 0; k < b_.nfree; ++k) pb += b_.basis.col(k) * qb[k];
    const Eigen::Vector3d dv = pa - pb;
    const double dist = dv.norm();
    residuals[0] = d_ - dist;
    if (jacobians) {
      const Eigen::Vector3d u = dist > 1e-12 ? Eigen::Vector3d(dv / dist) : Eigen::Vector3d::Zero();
      block = 0;
      if (a_.nfree) {
        if (jacobians[block])
          for (int k = 0; k < a_.nfree; ++k) jacobians[block][k] = -u.dot(a_.basis.col(k));
        ++block;
      }
      if (b_.nfree && jacobians[block])
        for (int k = 0; k < b_.nfree; ++k) jacobians[block][k] = u.dot(b_.basis.col(k));
    }
    return true;
  }

 private:
  AnchorParam a_, b_;
  double d_;
};

}  // namespace

PaperSolveReport solve_paper_ceres(const FrameModel& frame, const std::vector<Measurement>& meas,
                                   int max_iterations, Eigen::VectorXd& q) {
  PaperSolveReport rep;
  if (frame.nfree == 0) {
    rep.usable = true;
    return rep;
  }
  ceres::Problem problem;
  for (const Measurement& m : meas) {
    const AnchorParam& a = frame.params[static_cast<std::size_t>(m.i)];
    const AnchorParam& b = frame.params[static_cast<std::size_t>(m.j)];
    if (a.nfree == 0 && b.nfree == 0) continue;
    std::vector<double*> blocks;
    if (a.nfree) blocks.push_back(q.data() + a.offset);
    if (b.nfree) blocks.push_back(q.data() + b.offset);
    problem.AddResidualBlock(new RangeCost(a, b, m.d), nullptr, blocks);
  }
  ceres::Solver::Options opt;
  opt.linear_solver_type = frame.nfree > 60 ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
  opt.max_num_iterations = max_iterations;
  opt.num_threads = 1;
  opt.logging_type = ceres::SILENT;
  opt.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);
  rep.iterations = static_cast<int>(summary.iterations.size());
  rep.usable = summary.IsSolutionUsable() && q.allFinite();
  rep.message = summary.message;
  return rep;
}

}  // namespace uwb::calibration::detail
