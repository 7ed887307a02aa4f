// The start and search stages of Method::Robust: a start (the previous map, else MDS), the staged
// robust solve, a retry from MDS when the previous map was a poor start, and, where clear outliers
// remain, escapes of stuck anchors and consensus starts.
#include "calibrator_impl.hpp"


#include <algorithm>
#include <cmath>
#include <map>

namespace uwb::calibration {

using namespace detail;

LossSpec Calibrator::Impl::final_loss() const { return LossSpec{options.loss, options.loss_scale, options.nlos_one_sided}; }

bool Calibrator::Impl::clear_outlier(const LossSpec& loss, std::size_t k) const {
  const double r = search.res[k] / round.set.list[k].sigma;
  return is_discounted(loss, r) && std::abs(r) > (4.0 / 3.0) * loss.scale &&
         std::abs(search.res[k]) > options.min_outlier_m;
}

bool Calibrator::Impl::any_clear_outlier(const Problem& p, const LossSpec& loss, const Eigen::VectorXd& xv) {
  residuals_m(p, xv, search.res, search.solver);
  for (std::size_t k = 0; k < search.res.size(); ++k)
    if (clear_outlier(loss, k)) return true;
  return false;
}

double Calibrator::Impl::discounted_fraction(const Problem& p, const LossSpec& loss, const Eigen::VectorXd& xv) {
  auto& res = search.res;
  residuals_m(p, xv, res, search.solver);
  std::size_t k = 0;
  for (std::size_t m = 0; m < res.size(); ++m)
    if (is_discounted(loss, res[m] / round.set.list[m].sigma)) ++k;
  return res.empty() ? 0.0 : static_cast<double>(k) / static_cast<double>(res.size());
}

// How far a range may be from a start point set and still agree with it (consensus starts, rival
// maps): 6 median sigmas, at least 0.15 m.
double Calibrator::Impl::consensus_tolerance() {
  auto& sig = search.sig;
  sig.clear();
  for (const auto& m : round.set.list) sig.push_back(m.sigma);
  if (sig.empty()) return 0.15;
  std::nth_element(sig.begin(), sig.begin() + static_cast<std::ptrdiff_t>(sig.size() / 2), sig.end());
  return std::max(0.15, 6.0 * sig[sig.size() / 2]);
}

bool Calibrator::Impl::start_from_mds(const std::vector<AnchorSpec>& anchors, const Problem& p, Eigen::VectorXd& out,
                                      std::string& reason) {
  const FrameModel& frame = round.frame;
  double extent = 0.0;
  if (!mds_start(anchors, frame.dims, round.set, search.mds, search.start_points, extent, reason)) return false;
  if (frame.kind != FrameKind::Pinned && extent < options.min_extent_m) return refuse_flat(extent, reason);
  align_to_frame(frame, anchors, search.start_points, round.previous());
  to_params(frame, p, search.start_points, nullptr, out);
  return true;
}

// The previous map when it has every anchor (it also decides the mirror image), else MDS.
bool Calibrator::Impl::start(const std::vector<AnchorSpec>& anchors, const Problem& p, bool& from_previous,
                             std::string& reason) {
  from_previous = round.prev_complete;
  if (!from_previous) return start_from_mds(anchors, p, summary.x, reason);
  auto& points = search.start_points;
  points.resize(anchors.size());
  for (std::size_t i = 0; i < anchors.size(); ++i) points[i] = *round.prev[i];
  align_to_frame(round.frame, anchors, points, &round.prev);
  to_params(round.frame, p, points, nullptr, summary.x);
  return true;
}

// Least squares; where it leaves clear outliers, back to the start through a Huber stage, then the
// final loss. Returns the final cost.
double Calibrator::Impl::solve_stages(const Problem& p, Eigen::VectorXd& xv, int& iterations, bool& singular) {
  const LossSpec loss = final_loss();
  const LossSpec huber{Loss::Huber, options.loss == Loss::Huber ? options.loss_scale : options.warm_start_scale,
                       options.nlos_one_sided};
  auto& solver = search.solver;
  singular = false;
  if (loss.kind != Loss::Trivial) {
    // Clean rounds: plain least squares converges in a few Gauss-Newton steps, and when it
    // leaves no clear outlier the final loss (quadratic inside its scale) only confirms it.
    search.x_start = xv;
    const SolveReport r0 = solve_lm(p, LossSpec{}, options.max_iterations, xv, solver);
    iterations += r0.iterations;
    if (!r0.singular && !any_clear_outlier(p, loss, xv)) {
      const SolveReport rf = solve_lm(p, loss, options.max_iterations, xv, solver);
      iterations += rf.iterations;
      singular = rf.singular;
      return rf.cost;
    }
    xv = search.x_start;  // outliers: back to the start, through the Huber stage
  }
  SolveReport r1;
  if (loss.kind != Loss::Trivial) r1 = solve_lm(p, huber, options.max_iterations, xv, solver);
  iterations += r1.iterations;
  singular |= r1.singular;
  if (loss.kind == Loss::Huber) return r1.cost;
  const SolveReport r2 = solve_lm(p, loss, options.max_iterations, xv, solver);
  iterations += r2.iterations;
  singular |= r2.singular;
  return r2.cost;
}

bool Calibrator::Impl::robust_solve(const std::vector<AnchorSpec>& anchors, const Problem& p, Result& out,
                                    std::string& reason) {
  bool from_previous = false;
  if (!start(anchors, p, from_previous, reason)) return false;
  Eigen::VectorXd& x = summary.x;
  bool singular = false;
  const double cost = solve_stages(p, x, out.iterations, singular);
  if (from_previous && (singular || discounted_fraction(p, final_loss(), x) > 0.25)) {
    // The previous map may be too far from the anchors' new places: try the MDS start as well.
    Eigen::VectorXd& x_mds = search.x_mds;
    if (start_from_mds(anchors, p, x_mds, reason)) {
      bool singular_alt = false;
      const double cost_alt = solve_stages(p, x_mds, out.iterations, singular_alt);
      if (!singular_alt && (singular || cost_alt < cost)) {
        x.swap(x_mds);
        singular = false;
        out.notes.push_back("the previous map was a poor start; solved from MDS instead");
      }
    }
  }
  // Clear outliers (NLOS) may have bent the start: escape single stuck anchors, and try the
  // consensus start as well. Clean rounds skip both.
  if (!singular && final_loss().kind != Loss::Trivial && any_clear_outlier(p, final_loss(), x) &&
      !search_outliers(anchors, p, out, reason))
    return false;
  if (singular) reason = "degenerate geometry: the normal equations are singular at the solution";
  return !singular;
}

// Choosing by counting consistent ranges needs every anchor over-determined even after one of its
// pairs is dropped (dims + 2 pairs); below that (4 anchors in 2-D) dropping any one pair explains
// the round, so the best consensus start is refined with the final loss and kept when its robust
// cost is lower.
bool Calibrator::Impl::search_outliers(const std::vector<AnchorSpec>& anchors, const Problem& p, Result& out,
                                       std::string& reason) {
  const std::size_t n = anchors.size();
  std::vector<int> degree(n, 0);
  std::map<std::pair<int, int>, char> pairs;
  for (const auto& m : round.set.list) pairs[{std::min(m.i, m.j), std::max(m.i, m.j)}] = 1;
  for (const auto& kv : pairs) {
    ++degree[static_cast<std::size_t>(kv.first.first)];
    ++degree[static_cast<std::size_t>(kv.first.second)];
  }
  const bool by_consensus = *std::min_element(degree.begin(), degree.end()) >= round.frame.dims + 2;
  escape_local_minima(anchors, p, final_loss(), summary.x, out.iterations, by_consensus);
  // Some ranges disagree: NLOS may have bent the start. Try the consensus start as well.
  const double bias = p.with_bias ? summary.x(p.bias_index()) : 0.0;
  const double tol = consensus_tolerance();
  const int bases = n <= 16 ? 8 : 3;
  if (!consensus_starts(anchors, round.frame.dims, round.set, bias, tol, bases, search.start_sets)) return true;
  if (!by_consensus) {
    refine_consensus_start(anchors, p, out);
    return true;
  }
  if (round.prev_complete) {  // one more start: where the anchors were
    search.start_sets.emplace_back();
    for (const auto& q : round.prev) search.start_sets.back().push_back(*q);
  }
  double best = choose_by_consensus(anchors, p, tol, out);
  best = try_suspect_places(anchors, p, tol, best, out);
  const std::string why = rival_map(anchors, p, final_loss(), summary.x, best, 2.0 * tol);
  if (!why.empty() && note_ambiguity(why)) {
    reason = why;
    return false;
  }
  return true;
}

// The first consensus start, refined with the final loss, replaces the solution when its
// robust cost is lower.
void Calibrator::Impl::refine_consensus_start(const std::vector<AnchorSpec>& anchors, const Problem& p,
                                              Result& out) {
  const LossSpec loss = final_loss();
  Eigen::VectorXd& x = summary.x;
  Eigen::VectorXd& x_cons = search.x_cons;
  const Eigen::VectorXd x_before = x;  // the consensus start takes its bias and offsets
  auto& points = search.start_sets.front();
  align_to_frame(round.frame, anchors, points, round.previous());
  to_params(round.frame, p, points, &x_before, x_cons);
  const SolveReport rc = solve_lm(p, loss, options.max_iterations, x_cons, search.solver);
  out.iterations += rc.iterations;
  if (rc.singular) return;
  escape_local_minima(anchors, p, loss, x_cons, out.iterations, false);
  if (robust_cost(p, loss, x_cons, search.solver) < robust_cost(p, loss, x, search.solver) - 1e-9) x.swap(x_cons);
}

// Each base's start is a candidate outlier set: refine each with a tail that does not
// pull (Bounded), keep the one that explains the most ranges (consensus cost), the current
// solution included. The candidates stay in search.candidates for rival_map. Returns the best cost.
double Calibrator::Impl::choose_by_consensus(const std::vector<AnchorSpec>& anchors, const Problem& p, double tol,
                                             Result& out) {
  const LossSpec loss = final_loss();
  const LossSpec bounded{Loss::Bounded, loss.scale, loss.one_sided};
  Eigen::VectorXd& x = summary.x;
  Eigen::VectorXd& x_cons = search.x_cons;
  auto& solver = search.solver;
  const Eigen::VectorXd x_before = x;  // the consensus starts take its bias and offsets
  if (loss.kind != Loss::Bounded) {
    // The Cauchy tail still pulls: along a weak direction of the geometry a few NLOS ranges can
    // drag anchors metres.
    x_cons = x;
    const SolveReport rb = solve_lm(p, bounded, options.max_iterations, x_cons, solver);
    out.iterations += rb.iterations;
    if (!rb.singular && consensus_cost(p, loss, x_cons, solver) < consensus_cost(p, loss, x, solver)) x.swap(x_cons);
  }
  double best = consensus_cost(p, loss, x, solver);
  search.candidates.clear();
  search.candidates.emplace_back(best, x);
  search.starts.clear();
  for (auto& points : search.start_sets) {
    align_to_frame(round.frame, anchors, points, round.previous());
    to_params(round.frame, p, points, &x_before, x_cons);
    // Bases often grow the same start: refine each distinct one once.
    bool seen = false;
    for (const auto& s0 : search.starts) seen = seen || (s0 - x_cons).lpNorm<Eigen::Infinity>() < tol;
    if (seen) continue;
    search.starts.push_back(x_cons);
    // Already near a consensus: no Huber stage (it would let the NLOS ranges pull it back).
    const SolveReport rc = solve_lm(p, bounded, options.max_iterations, x_cons, solver);
    out.iterations += rc.iterations;
    if (rc.singular) continue;
    escape_local_minima(anchors, p, bounded, x_cons, out.iterations, true);
    const double c = consensus_cost(p, loss, x_cons, solver);
    search.candidates.emplace_back(c, x_cons);
    if (c < best - 1e-9) {
      best = c;
      x.swap(x_cons);
    }
  }
  return best;
}

void Calibrator::Impl::escape_local_minima(const std::vector<AnchorSpec>& anchors, const detail::Problem& p,
                                           const detail::LossSpec& loss, Eigen::VectorXd& xv, int& iterations,
                                           bool by_consensus) {
  auto cost_of = [&](const Eigen::VectorXd& v) {
    return by_consensus ? consensus_cost(p, loss, v, search.solver) : robust_cost(p, loss, v, search.solver);
  };
  if (loss.kind == Loss::Trivial) return;
  double cost = cost_of(xv);
  for (int pass = 0; pass < 3; ++pass) {
    collect_suspects(p, loss, xv);
    if (search.suspects.empty()) return;
    bool improved = false;
    const std::vector<int> round_suspects = search.suspects;
    for (int k : round_suspects) {
      // One anchor at a time: move it to its best candidate, re-solve everything, keep if better.
      positions_of(round.frame, xv.head(round.frame.nfree), search.positions);
      const double bias = p.with_bias ? xv(p.bias_index()) : 0.0;
      const std::vector<int> one{k};
      if (relocalize_anchors(round.frame, round.set.list, loss, bias, one, search.positions, search.relo) == 0) continue;
      align_to_frame(round.frame, anchors, search.positions, round.previous());
      to_params(round.frame, p, search.positions, &xv, search.x_alt);
      const SolveReport r = solve_lm(p, loss, options.max_iterations, search.x_alt, search.solver);
      iterations += r.iterations;
      const double c_alt = r.singular ? cost : cost_of(search.x_alt);
      if (!r.singular && c_alt < cost - 1e-6 * (1.0 + cost)) {
        xv = search.x_alt;
        cost = c_alt;
        improved = true;
      }
    }
    if (!improved) return;
  }
}

// Two candidate solutions (different starts, so different sets of discounted ranges) that explain
// the ranges about equally well (consensus costs within min_consensus_gap discounted ranges) but
// put some anchor more than min_shift_m apart: the round cannot tell which ranges are NLOS.
std::string Calibrator::Impl::rival_map(const std::vector<AnchorSpec>& anchors, const detail::Problem& p,
                                        const detail::LossSpec& loss, const Eigen::VectorXd& best_x, double best_cost,
                                        double min_shift_m) {
  const double gap = options.min_consensus_gap * 0.5 * loss.scale * loss.scale;
  positions_of(round.frame, best_x.head(round.frame.nfree), search.positions);
  normalize(round.frame, search.positions, round.previous());
  for (const auto& [c, xc] : search.candidates) {
    if (!(c < best_cost + gap)) continue;
    positions_of(round.frame, xc.head(round.frame.nfree), search.rival_positions);
    normalize(round.frame, search.rival_positions, round.previous());
    double shift = 0.0;
    std::size_t who = 0;
    for (std::size_t i = 0; i < search.positions.size(); ++i) {
      const double d = (search.positions[i] - search.rival_positions[i]).norm();
      if (d > shift) {
        shift = d;
        who = i;
      }
    }
    if (shift <= min_shift_m) continue;
    for (std::size_t i = 0; i < search.positions.size(); ++i) {
      const Eigen::Vector3d d = search.rival_positions[i] - search.positions[i];
      ambiguity.growth[i] += d * d.transpose();
    }
    int disagree_best = 0, disagree_rival = 0;
    residuals_m(p, best_x, search.res, search.solver);
    for (std::size_t k = 0; k < search.res.size(); ++k) disagree_best += is_discounted(loss, search.res[k] / round.set.list[k].sigma);
    residuals_m(p, xc, search.res, search.solver);
    for (std::size_t k = 0; k < search.res.size(); ++k) disagree_rival += is_discounted(loss, search.res[k] / round.set.list[k].sigma);
    return "ambiguous outlier: two maps explain the ranges about equally well (" + std::to_string(disagree_best) +
           " and " + std::to_string(disagree_rival) + " of " + std::to_string(search.res.size()) +
           " ranges disagree, NLOS?) but place anchor " + std::to_string(anchors[who].id) + " " + fmt_m(shift) +
           " apart; add anchors or ranges";
  }
  return {};
}

}  // namespace uwb::calibration
