// Levenberg-Marquardt over the frame's free coordinates (and an optional common range bias),
// analytic Jacobians, dense normal equations, robust losses by iteratively reweighting.
#pragma once

#include "frame_model.hpp"
#include "measurements.hpp"
#include "robust_loss.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <vector>

namespace uwb::calibration::detail {

enum class WeightMode {
  Irls,         // rho'(s): the Gauss-Newton model of the robust cost
  Information,  // max(rho' + 2 s rho'', 0): the observed information, used for covariances
};

struct SolverWorkspace {
  Eigen::MatrixXd h, a;
  Eigen::VectorXd g, step, x_new;
  Eigen::LLT<Eigen::MatrixXd> llt;
  std::vector<Eigen::Vector3d> pos;
};

struct SolveReport {
  int iterations = 0;
  bool converged = false;
  bool singular = false;  // the normal equations could not be factorised even with damping
  double cost = 0.0;
};

struct Problem {
  const FrameModel* frame = nullptr;
  const std::vector<Measurement>* meas = nullptr;
  bool with_bias = false;
  int size() const { return frame->nfree + (with_bias ? 1 : 0); }
};

double robust_cost(const Problem& p, const LossSpec& loss, const Eigen::VectorXd& x, SolverWorkspace& ws);

// The truncated-quadratic cost 1/2 sum min(r^2, a^2) (one-sided: only r > 0 is truncated), a =
// loss.scale: every discounted range costs the same however long it is, so of two solutions the
// one that explains more ranges wins. It chooses between candidate solutions (different outlier
// sets); the Cauchy cost would prefer spreading the error over many ranges just past the scale
// to a few long NLOS ranges.
double consensus_cost(const Problem& p, const LossSpec& loss, const Eigen::VectorXd& x, SolverWorkspace& ws);

// Fills ws.h (lower triangle) and ws.g at x.
void normal_equations(const Problem& p, const LossSpec& loss, WeightMode mode, const Eigen::VectorXd& x,
                      SolverWorkspace& ws);

SolveReport solve_lm(const Problem& p, const LossSpec& loss, int max_iterations, Eigen::VectorXd& x,
                     SolverWorkspace& ws);

// Leverage w J H^-1 J^T of every measurement at x, with the Information weights and hinv = H^-1.
void leverages(const Problem& p, const LossSpec& loss, const Eigen::VectorXd& x, const Eigen::MatrixXd& hinv,
               std::vector<double>& out, SolverWorkspace& ws);

// Residual of every measurement in metres (measured - fitted - bias).
void residuals_m(const Problem& p, const Eigen::VectorXd& x, std::vector<double>& out, SolverWorkspace& ws);

}  // namespace uwb::calibration::detail
