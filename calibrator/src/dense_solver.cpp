#include "dense_solver.hpp"

#include <algorithm>
#include <cmath>

namespace uwb::calibration::detail {
namespace {

void compute_positions(const FrameModel& frame, const Eigen::VectorXd& x, std::vector<Eigen::Vector3d>& pos) {
  pos.resize(frame.params.size());
  for (std::size_t i = 0; i < frame.params.size(); ++i) {
    const AnchorParam& a = frame.params[i];
    Eigen::Vector3d p = a.origin;
    for (int k = 0; k < a.nfree; ++k) p += a.basis.col(k) * x(a.offset + k);
    pos[i] = p;
  }
}

}  // namespace

double robust_cost(const Problem& p, const LossSpec& loss, const Eigen::VectorXd& x, SolverWorkspace& ws) {
  compute_positions(*p.frame, x, ws.pos);
  double cost = 0.0;
  for (const Measurement& m : *p.meas) {
    const double dist = (ws.pos[static_cast<std::size_t>(m.i)] - ws.pos[static_cast<std::size_t>(m.j)]).norm();
    cost += evaluate_loss(loss, (m.d - dist - p.offset_of(x, m)) / m.sigma).rho;
  }
  return 0.5 * cost + p.prior_cost(x);
}

double consensus_cost(const Problem& p, const LossSpec& loss, const Eigen::VectorXd& x, SolverWorkspace& ws) {
  compute_positions(*p.frame, x, ws.pos);
  const double a2 = loss.scale * loss.scale;
  double cost = 0.0;
  for (const Measurement& m : *p.meas) {
    const double dist = (ws.pos[static_cast<std::size_t>(m.i)] - ws.pos[static_cast<std::size_t>(m.j)]).norm();
    const double r = (m.d - dist - p.offset_of(x, m)) / m.sigma;
    cost += (loss.one_sided && r < 0.0) ? r * r : std::min(r * r, a2);
  }
  return 0.5 * cost + p.prior_cost(x);
}

void residuals_m(const Problem& p, const Eigen::VectorXd& x, std::vector<double>& out, SolverWorkspace& ws) {
  compute_positions(*p.frame, x, ws.pos);
  out.resize(p.meas->size());
  for (std::size_t k = 0; k < p.meas->size(); ++k) {
    const Measurement& m = (*p.meas)[k];
    out[k] = m.d - (ws.pos[static_cast<std::size_t>(m.i)] - ws.pos[static_cast<std::size_t>(m.j)]).norm() -
             p.offset_of(x, m);
  }
}

// One measurement at the current positions: its whitened residual and the nonzero entries of its
// whitened Jacobian row (d residual / d free coordinates, over sigma): the free coordinates of both
// anchors, then the bias and the two devices' offsets.
struct WhitenedTerm {
  double r = 0.0;
  int cnt = 0;
  int idx[9];
  double val[9];
};

static WhitenedTerm whitened_term(const Problem& p, const std::vector<Eigen::Vector3d>& pos, const Measurement& m,
                                  const Eigen::VectorXd& x) {
  const AnchorParam& pa = p.frame->params[static_cast<std::size_t>(m.i)];
  const AnchorParam& pb = p.frame->params[static_cast<std::size_t>(m.j)];
  const Eigen::Vector3d dv = pos[static_cast<std::size_t>(m.i)] - pos[static_cast<std::size_t>(m.j)];
  const double dist = dv.norm();
  const double inv_sigma = 1.0 / m.sigma;
  WhitenedTerm t;
  t.r = (m.d - dist - p.offset_of(x, m)) * inv_sigma;
  if (dist > 1e-12) {
    const Eigen::Vector3d u = dv / dist;
    for (int c = 0; c < pa.nfree; ++c) {
      t.idx[t.cnt] = pa.offset + c;
      t.val[t.cnt++] = -u.dot(pa.basis.col(c)) * inv_sigma;
    }
    for (int c = 0; c < pb.nfree; ++c) {
      t.idx[t.cnt] = pb.offset + c;
      t.val[t.cnt++] = u.dot(pb.basis.col(c)) * inv_sigma;
    }
  }
  if (p.with_bias) {
    t.idx[t.cnt] = p.bias_index();
    t.val[t.cnt++] = -inv_sigma;
  }
  if (p.with_offsets()) {
    t.idx[t.cnt] = p.offset_index(m.i);
    t.val[t.cnt++] = -inv_sigma;
    t.idx[t.cnt] = p.offset_index(m.j);
    t.val[t.cnt++] = -inv_sigma;
  }
  return t;
}

double Problem::prior_cost(const Eigen::VectorXd& x) const {
  double c = 0.0;
  for (int i = 0; i < anchors() && with_bias; ++i) {
    if (carries(i)) {
      const CarriedPrior& cp = (*carried)[static_cast<std::size_t>(i)];
      const double r = device_offset(x, i) - cp.mean;
      c += r * r * cp.inv_var;
    }
    if (with_offsets()) c += x(offset_index(i)) * x(offset_index(i)) / (offset_sigma * offset_sigma);
  }
  return 0.5 * c;
}

// A device's carried offset: residual o_i - mean with Jacobian 1/2 on b and 1 on d_i.
static void add_carried_prior(const Problem& p, int i, const Eigen::VectorXd& x, SolverWorkspace& ws) {
  const CarriedPrior& cp = (*p.carried)[static_cast<std::size_t>(i)];
  const double r = p.device_offset(x, i) - cp.mean;
  const int b = p.bias_index();
  ws.h(b, b) += 0.25 * cp.inv_var;
  ws.g(b) += 0.5 * cp.inv_var * r;
  if (!p.with_offsets()) return;
  const int k = p.offset_index(i);  // k > b: the lower triangle is (k, b)
  ws.h(k, k) += cp.inv_var;
  ws.h(k, b) += 0.5 * cp.inv_var;
  ws.g(k) += cp.inv_var * r;
}

// The priors (Problem::prior_cost) as pseudo-measurements: d_i ~ N(0, offset_sigma^2) adds
// 1 / offset_sigma^2 to the diagonal and d_i / offset_sigma^2 to the gradient; a carried offset
// adds its whitened term.
static void add_offset_prior(const Problem& p, const Eigen::VectorXd& x, SolverWorkspace& ws) {
  if (!p.with_bias) return;
  const double w = p.with_offsets() ? 1.0 / (p.offset_sigma * p.offset_sigma) : 0.0;
  for (int i = 0; i < p.anchors(); ++i) {
    if (p.carries(i)) add_carried_prior(p, i, x, ws);
    if (!p.with_offsets()) continue;
    const int k = p.offset_index(i);
    ws.h(k, k) += w;
    ws.g(k) += w * x(k);
  }
}

void normal_equations(const Problem& p, const LossSpec& loss, WeightMode mode, const Eigen::VectorXd& x,
                      SolverWorkspace& ws) {
  const FrameModel& frame = *p.frame;
  const int n = p.size();
  compute_positions(frame, x, ws.pos);
  ws.h.setZero(n, n);
  ws.g.setZero(n);
  add_offset_prior(p, x, ws);
  for (const Measurement& m : *p.meas) {
    const WhitenedTerm t = whitened_term(p, ws.pos, m, x);
    const LossValue lv = evaluate_loss(loss, t.r);
    const double w = mode == WeightMode::Irls ? lv.d1 : std::max(lv.d1 + 2.0 * t.r * t.r * lv.d2, 0.0);
    // The IRLS gradient uses rho' whatever the mode (it is only used by the solver).
    const double wg = lv.d1 * t.r;
    for (int s = 0; s < t.cnt; ++s) {
      ws.g(t.idx[s]) += wg * t.val[s];
      const double ws_val = w * t.val[s];
      for (int q = 0; q < t.cnt; ++q)
        if (t.idx[s] >= t.idx[q]) ws.h(t.idx[s], t.idx[q]) += ws_val * t.val[q];
    }
  }
}

void leverages(const Problem& p, const LossSpec& loss, const Eigen::VectorXd& x, const Eigen::MatrixXd& hinv,
               std::vector<double>& out, SolverWorkspace& ws) {
  const FrameModel& frame = *p.frame;
  compute_positions(frame, x, ws.pos);
  out.assign(p.meas->size(), 0.0);
  for (std::size_t k = 0; k < p.meas->size(); ++k) {
    const WhitenedTerm t = whitened_term(p, ws.pos, (*p.meas)[k], x);
    const LossValue lv = evaluate_loss(loss, t.r);
    const double w = std::max(lv.d1 + 2.0 * t.r * t.r * lv.d2, 0.0);
    double h = 0.0;
    for (int s = 0; s < t.cnt; ++s)
      for (int q = 0; q < t.cnt; ++q) h += t.val[s] * hinv(t.idx[s], t.idx[q]) * t.val[q];
    out[k] = w * h;
  }
}

SolveReport solve_lm(const Problem& p, const LossSpec& loss, int max_iterations, Eigen::VectorXd& x,
                     SolverWorkspace& ws) {
  SolveReport rep;
  const int n = p.size();
  rep.cost = robust_cost(p, loss, x, ws);
  if (n == 0) {
    rep.converged = true;
    return rep;
  }
  double lambda = 1e-4;
  double nu = 2.0;
  for (int it = 0; it < max_iterations; ++it) {
    normal_equations(p, loss, WeightMode::Irls, x, ws);
    ++rep.iterations;
    if (ws.g.lpNorm<Eigen::Infinity>() < 1e-12) {
      rep.converged = true;
      break;
    }
    bool accepted = false;
    while (!accepted) {
      ws.a = ws.h;
      for (int k = 0; k < n; ++k) ws.a(k, k) += lambda * std::max(ws.h(k, k), 1e-9);
      ws.llt.compute(ws.a.selfadjointView<Eigen::Lower>());
      if (ws.llt.info() != Eigen::Success) {
        lambda *= 10.0;
        if (lambda > 1e12) {
          rep.singular = true;
          return rep;
        }
        continue;
      }
      ws.step = -ws.llt.solve(ws.g);
      ws.x_new = x + ws.step;
      const double cost_new = robust_cost(p, loss, ws.x_new, ws);
      // Predicted decrease of the damped quadratic model.
      double pred = 0.0;
      for (int k = 0; k < n; ++k) pred += ws.step(k) * (lambda * std::max(ws.h(k, k), 1e-9) * ws.step(k) - ws.g(k));
      pred *= 0.5;
      if (cost_new < rep.cost) {
        const double decrease = rep.cost - cost_new;
        const double rho = pred > 0.0 ? decrease / pred : 0.0;
        x.swap(ws.x_new);
        rep.cost = cost_new;
        lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
        nu = 2.0;
        accepted = true;
        if (ws.step.norm() <= 1e-9 * (x.norm() + 1e-9) || decrease <= 1e-9 * (rep.cost + 1e-9)) {
          rep.converged = true;
          return rep;
        }
      } else {
        if (ws.step.norm() <= 1e-12 * (x.norm() + 1e-12)) {  // cannot improve: a minimum
          rep.converged = true;
          return rep;
        }
        lambda *= nu;
        nu *= 2.0;
        if (lambda > 1e16) {
          rep.converged = true;
          return rep;
        }
      }
    }
  }
  return rep;
}

}  // namespace uwb::calibration::detail
