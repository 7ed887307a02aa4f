// Levenberg-Marquardt over the frame's free coordinates, an optional common range bias b and
// optional per-device range offsets d_i, with analytic Jacobians, dense normal equations and robust
// losses by iteratively reweighting.
//
// The range model: measured(i, j) = |p_i - p_j| + b + d_i + d_j + e. b is the offset every range
// shares (twice the devices' mean antenna delay); d_i is device i's own share about it, with the
// prior d_i ~ N(0, offset_sigma^2): a Gaussian pseudo-measurement d_i / offset_sigma in the cost.
// The prior makes d identifiable whatever the network (b + d_i + d_j alone trades d against b),
// and the data move d_i only as far as they outweigh the prior.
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

// A device's offset o_i = b / 2 + d_i carried from earlier maps: the pseudo-measurement
// (o_i - mean) / sigma, beside d_i's prior N(0, offset_sigma^2). That prior stays in every round:
// dropped, nothing would hold the devices' shares against the pairs' systematic errors, which
// robots standing still see again in every round (on TIERS the shares then drift apart by 0.3 m
// over 17 rounds). Kept, a round repeated k times weighs the prior and the data alike, so the
// carried estimate is the single round's, with its variance floored (OffsetCarry).
struct CarriedPrior {
  bool known = false;
  double mean = 0.0;
  double inv_var = 0.0;
};

struct Problem {
  const FrameModel* frame = nullptr;
  const std::vector<Measurement>* meas = nullptr;
  bool with_bias = false;
  double offset_sigma = 0.0;  // > 0 (with with_bias): per-device offsets d_i are parameters too
  const std::vector<CarriedPrior>* carried = nullptr;  // by anchor index (with with_bias); may be empty
  bool with_offsets() const { return with_bias && offset_sigma > 0.0; }
  bool carries(int i) const {
    return with_bias && carried && !carried->empty() && (*carried)[static_cast<std::size_t>(i)].known;
  }
  double device_offset(const Eigen::VectorXd& x, int i) const {
    return 0.5 * x(bias_index()) + (with_offsets() ? x(offset_index(i)) : 0.0);
  }
  int anchors() const { return static_cast<int>(frame->params.size()); }
  int bias_index() const { return frame->nfree; }           // valid with with_bias
  int offset_index(int i) const { return frame->nfree + 1 + i; }  // valid with with_offsets()
  int size() const { return frame->nfree + (with_bias ? 1 : 0) + (with_offsets() ? anchors() : 0); }
  // What the model adds to the distance of a measurement: b + d_i + d_j.
  double offset_of(const Eigen::VectorXd& x, const Measurement& m) const {
    if (!with_bias) return 0.0;
    double o = x(bias_index());
    if (with_offsets()) o += x(offset_index(m.i)) + x(offset_index(m.j));
    return o;
  }
  // The priors' share of the cost: 1/2 sum (d_i / offset_sigma)^2, and 1/2 sum (o_i - mean_i)^2 /
  // var_i over the devices with a carried offset.
  double prior_cost(const Eigen::VectorXd& x) const;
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

// Residual of every measurement in metres (measured - fitted distance - b - d_i - d_j).
void residuals_m(const Problem& p, const Eigen::VectorXd& x, std::vector<double>& out, SolverWorkspace& ws);

}  // namespace uwb::calibration::detail
