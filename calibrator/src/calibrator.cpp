#include "uwb/calibration/calibrator.hpp"

#include "dense_solver.hpp"
#include "frame_model.hpp"
#include "geometry_checks.hpp"
#include "graph_checks.hpp"
#include "initial_guess.hpp"
#include "measurements.hpp"
#include "paper_solver.hpp"
#include "relocalization.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace uwb::calibration {

using namespace detail;

std::vector<AnchorPosition> Result::positions() const {
  std::vector<AnchorPosition> out;
  out.reserve(anchors.size());
  for (const auto& a : anchors) out.push_back({a.id, a.position});
  return out;
}

namespace {

Result refuse(Result r, std::string reason) {
  r.ok = false;
  r.reason = std::move(reason);
  r.anchors.clear();
  r.discounted.clear();
  return r;
}

std::string fmt_m(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g m", v);
  return buf;
}

std::string drop_summary(const InputCounts& c) {
  std::string s;
  auto add = [&](std::size_t n, const char* what) {
    if (!n) return;
    s += (s.empty() ? " (dropped " : ", ") + std::to_string(n) + " " + what;
  };
  add(c.dropped_invalid, "invalid (NaN, non-positive or absurd) ranges");
  add(c.dropped_unknown_id, "ranges with unknown anchor ids");
  add(c.dropped_self, "self-ranges");
  if (!s.empty()) s += " of " + std::to_string(c.received) + ")";
  return s;
}

std::string validate_options(const Options& o) {
  if (o.dimensions != 2 && o.dimensions != 3)
    return "invalid options: dimensions must be 2 or 3, got " + std::to_string(o.dimensions);
  if (!(o.loss_scale > 0.0) || !std::isfinite(o.loss_scale)) return "invalid options: loss_scale must be > 0";
  if (!(o.warm_start_scale > 0.0) || !std::isfinite(o.warm_start_scale))
    return "invalid options: warm_start_scale must be > 0";
  if (!(o.default_sigma_m > 0.0) || !std::isfinite(o.default_sigma_m))
    return "invalid options: default_sigma_m must be > 0";
  if (!(o.min_sigma_m > 0.0)) return "invalid options: min_sigma_m must be > 0";
  if (!(o.systematic_sigma_m >= 0.0) || !std::isfinite(o.systematic_sigma_m))
    return "invalid options: systematic_sigma_m must be >= 0";
  if (!(o.offset_sigma_m >= 0.0) || !std::isfinite(o.offset_sigma_m))
    return "invalid options: offset_sigma_m must be >= 0";
  if (!(o.min_consensus_gap >= 0.0)) return "invalid options: min_consensus_gap must be >= 0";
  if (o.max_iterations < 1) return "invalid options: max_iterations must be >= 1";
  if (!(o.max_range_m > 0.0)) return "invalid options: max_range_m must be > 0";
  return {};
}

// The parameter vector of `positions` (projected onto the frame's free coordinates), with the
// range-offset part (bias, devices' offsets) copied from `tail` or zero.
void to_params(const FrameModel& frame, const Problem& p, const std::vector<Eigen::Vector3d>& positions,
               const Eigen::VectorXd* tail, Eigen::VectorXd& out) {
  const int nt = p.size() - frame.nfree;
  Eigen::VectorXd keep = tail && nt > 0 ? Eigen::VectorXd(tail->tail(nt)) : Eigen::VectorXd::Zero(nt);
  project(frame, positions, out);
  out.conservativeResize(p.size());
  if (nt > 0) out.tail(nt) = keep;
}

}  // namespace

struct Calibrator::Impl {
  Options options;
  FrameModel frame;
  MeasurementSet set;
  MdsWorkspace mds;
  SolverWorkspace solver;
  RelocalizationWorkspace relo;
  std::vector<int> suspects, suspect_count;
  std::vector<Eigen::Vector3d> config, positions;
  std::vector<std::optional<Eigen::Vector3d>> prev;
  std::vector<std::vector<Eigen::Vector3d>> configs;
  std::vector<Eigen::VectorXd> starts;
  Eigen::VectorXd x, x_alt, x_start, x_cons;
  std::vector<double> res;

  Result run(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
             const std::vector<AnchorPosition>* previous);
  bool start_from_mds(const std::vector<AnchorSpec>& anchors, const Problem& p, Eigen::VectorXd& out,
                      std::string& reason);
  double discounted_fraction(const Problem& p, const LossSpec& loss, const Eigen::VectorXd& xv);
  bool clear_outlier(const LossSpec& loss, std::size_t k) const {
    const double r = res[k] / set.list[k].sigma;
    return is_discounted(loss, r) && std::abs(r) > (4.0 / 3.0) * loss.scale && std::abs(res[k]) > options.min_outlier_m;
  }
  bool any_clear_outlier(const Problem& p, const LossSpec& loss, const Eigen::VectorXd& xv) {
    residuals_m(p, xv, res, solver);
    for (std::size_t k = 0; k < res.size(); ++k)
      if (clear_outlier(loss, k)) return true;
    return false;
  }
  std::string ambiguous_outlier(const std::vector<AnchorSpec>& anchors, const Problem& p, const LossSpec& loss,
                                const Eigen::VectorXd& xv, const Eigen::MatrixXd& hinv);
  std::vector<double> lev, sig;
  // How far a range may be from a configuration and still agree with it (consensus starts,
  // rival maps): 6 median sigmas, at least 0.15 m.
  double consensus_tolerance() {
    sig.clear();
    for (const auto& m : set.list) sig.push_back(m.sigma);
    if (sig.empty()) return 0.15;
    std::nth_element(sig.begin(), sig.begin() + static_cast<std::ptrdiff_t>(sig.size() / 2), sig.end());
    return std::max(0.15, 6.0 * sig[sig.size() / 2]);
  }
  std::string ambiguity;                  // an outlier suspected but not located (empty: none)
  std::vector<Eigen::Matrix3d> growth;    // per anchor: what its covariance grows by for it
  void report_offsets(const Problem& p, const Eigen::VectorXd& xv, const Eigen::MatrixXd& cov, Result& out) const;
  void grow_for_ambiguity(const std::vector<AnchorSpec>& anchors, Result& out) const;
  // Records an ambiguity (growth already added by the caller), or returns true: refuse instead.
  bool note_ambiguity(const std::string& why) {
    if (options.refuse_ambiguous_outliers) return true;
    if (ambiguity.empty()) ambiguity = why;
    return false;
  }
  void grow_anchor(std::size_t i, double radius_m) {
    const AnchorParam& a = frame.params[i];
    for (int c = 0; c < a.nfree; ++c) growth[i] += radius_m * radius_m * a.basis.col(c) * a.basis.col(c).transpose();
  }
  std::vector<std::pair<double, Eigen::VectorXd>> candidates;  // (consensus cost, solution)
  std::vector<Eigen::Vector3d> rival_positions;
  std::string rival_map(const std::vector<AnchorSpec>& anchors, const Problem& p, const LossSpec& loss,
                        const Eigen::VectorXd& best_x, double best_cost, double min_shift_m);
  // by_consensus: a move is kept when it lowers the consensus cost, else the robust cost.
  void escape_local_minima(const std::vector<AnchorSpec>& anchors, const Problem& p, const LossSpec& loss,
                           Eigen::VectorXd& xv, int& iterations, bool by_consensus);
};

void Calibrator::Impl::escape_local_minima(const std::vector<AnchorSpec>& anchors, const Problem& p,
                                           const LossSpec& loss, Eigen::VectorXd& xv, int& iterations,
                                           bool by_consensus) {
  auto cost_of = [&](const Eigen::VectorXd& v) {
    return by_consensus ? consensus_cost(p, loss, v, solver) : robust_cost(p, loss, v, solver);
  };
  if (loss.kind == Loss::Trivial) return;
  const std::size_t n = anchors.size();
  double cost = cost_of(xv);
  for (int round = 0; round < 3; ++round) {
    residuals_m(p, xv, res, solver);
    suspect_count.assign(n, 0);
    for (std::size_t k = 0; k < res.size(); ++k)
      if (clear_outlier(loss, k)) {
        ++suspect_count[static_cast<std::size_t>(set.list[k].i)];
        ++suspect_count[static_cast<std::size_t>(set.list[k].j)];
      }
    suspects.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (suspect_count[i] > 0) suspects.push_back(static_cast<int>(i));
    if (suspects.empty()) return;
    std::stable_sort(suspects.begin(), suspects.end(), [&](int a, int b) {
      return suspect_count[static_cast<std::size_t>(a)] > suspect_count[static_cast<std::size_t>(b)];
    });
    bool improved = false;
    const std::vector<int> round_suspects = suspects;
    for (int k : round_suspects) {
      // One anchor at a time: move it to its best candidate, re-solve everything, keep if better.
      positions_of(frame, xv.head(frame.nfree), positions);
      const double bias = p.with_bias ? xv(p.bias_index()) : 0.0;
      const std::vector<int> one{k};
      if (relocalize_anchors(frame, set.list, loss, bias, one, positions, relo) == 0) continue;
      align_to_frame(frame, anchors, positions, prev.empty() ? nullptr : &prev);
      to_params(frame, p, positions, &xv, x_alt);
      const SolveReport r = solve_lm(p, loss, options.max_iterations, x_alt, solver);
      iterations += r.iterations;
      const double c_alt = r.singular ? cost : cost_of(x_alt);
      if (!r.singular && c_alt < cost - 1e-6 * (1.0 + cost)) {
        xv = x_alt;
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
std::string Calibrator::Impl::rival_map(const std::vector<AnchorSpec>& anchors, const Problem& p,
                                        const LossSpec& loss, const Eigen::VectorXd& best_x, double best_cost,
                                        double min_shift_m) {
  const double gap = options.min_consensus_gap * 0.5 * loss.scale * loss.scale;
  positions_of(frame, best_x.head(frame.nfree), positions);
  normalize(frame, positions, prev.empty() ? nullptr : &prev);
  for (const auto& [c, xc] : candidates) {
    if (!(c < best_cost + gap)) continue;
    positions_of(frame, xc.head(frame.nfree), rival_positions);
    normalize(frame, rival_positions, prev.empty() ? nullptr : &prev);
    double shift = 0.0;
    std::size_t who = 0;
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const double d = (positions[i] - rival_positions[i]).norm();
      if (d > shift) {
        shift = d;
        who = i;
      }
    }
    if (shift <= min_shift_m) continue;
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const Eigen::Vector3d d = rival_positions[i] - positions[i];
      growth[i] += d * d.transpose();
    }
    int disagree_best = 0, disagree_rival = 0;
    residuals_m(p, best_x, res, solver);
    for (std::size_t k = 0; k < res.size(); ++k) disagree_best += is_discounted(loss, res[k] / set.list[k].sigma);
    residuals_m(p, xc, res, solver);
    for (std::size_t k = 0; k < res.size(); ++k) disagree_rival += is_discounted(loss, res[k] / set.list[k].sigma);
    return "ambiguous outlier: two maps explain the ranges about equally well (" + std::to_string(disagree_best) +
           " and " + std::to_string(disagree_rival) + " of " + std::to_string(res.size()) +
           " ranges disagree, NLOS?) but place anchor " + std::to_string(anchors[who].id) + " " + fmt_m(shift) +
           " apart; add anchors or ranges";
  }
  return {};
}

// A clear outlier (beyond 4/3 of the loss scale, 4 sigma by default, and min_outlier_m) is only identified when the kept ranges of its two
// anchors are checked by others: a kept pair with redundancy ~0 could be the NLOS one instead.
std::string Calibrator::Impl::ambiguous_outlier(const std::vector<AnchorSpec>& anchors, const Problem& p,
                                                const LossSpec& loss, const Eigen::VectorXd& xv,
                                                const Eigen::MatrixXd& hinv) {
  const std::size_t n = anchors.size();
  residuals_m(p, xv, res, solver);
  std::vector<char> near_outlier(n, 0);
  std::vector<std::pair<int, int>> outliers;
  std::vector<double> worst_outlier(n, 0.0);  // per anchor: its longest clear outlier, metres
  for (std::size_t k = 0; k < res.size(); ++k) {
    const Measurement& m = set.list[k];
    if (clear_outlier(loss, k)) {
      near_outlier[static_cast<std::size_t>(m.i)] = near_outlier[static_cast<std::size_t>(m.j)] = 1;
      outliers.emplace_back(std::min(m.i, m.j), std::max(m.i, m.j));
      for (int a : {m.i, m.j})
        worst_outlier[static_cast<std::size_t>(a)] = std::max(worst_outlier[static_cast<std::size_t>(a)], std::abs(res[k]));
    }
  }
  if (outliers.empty()) return {};
  // An anchor most of whose pairs disagree: the few that agree fix it, but so might another few
  // (NLOS ranges from the same anchor can meet at a wrong point as well as the clean ones at the
  // right one), and nothing tells the two apart.
  std::map<std::pair<int, int>, char> pair_state;  // 1: kept, 2: a clear outlier
  for (std::size_t k = 0; k < res.size(); ++k) {
    const Measurement& m = set.list[k];
    char& st = pair_state[{std::min(m.i, m.j), std::max(m.i, m.j)}];
    st = std::max<char>(st, is_discounted(loss, res[k] / m.sigma) ? 2 : 1);
  }
  std::vector<int> kept_pairs(n, 0), outlier_pairs(n, 0);
  for (const auto& [key, st] : pair_state) {
    auto& count = st == 2 ? outlier_pairs : kept_pairs;
    ++count[static_cast<std::size_t>(key.first)];
    ++count[static_cast<std::size_t>(key.second)];
  }
  for (std::size_t i = 0; i < n; ++i) {
    // (Anchors with fewer than dims + 2 pairs are left to the redundancy check below.)
    if (outlier_pairs[i] + kept_pairs[i] < frame.dims + 2) continue;
    if (outlier_pairs[i] < 2 || outlier_pairs[i] < kept_pairs[i]) continue;
    const int total = outlier_pairs[i] + kept_pairs[i];
    grow_anchor(i, worst_outlier[i]);
    return "ambiguous outlier: anchor " + std::to_string(anchors[i].id) + ": " + std::to_string(outlier_pairs[i]) +
           " of its " + std::to_string(total) + " ranged pairs disagree with the others (NLOS?); the remaining " +
           std::to_string(kept_pairs[i]) + " are too few to tell which ranges are wrong; add anchors or ranges";
  }
  leverages(p, loss, xv, hinv, lev, solver);
  std::map<std::pair<int, int>, double> pair_leverage;
  for (std::size_t k = 0; k < res.size(); ++k) {
    const Measurement& m = set.list[k];
    if (!near_outlier[static_cast<std::size_t>(m.i)] && !near_outlier[static_cast<std::size_t>(m.j)]) continue;
    if (is_discounted(loss, res[k] / m.sigma)) continue;
    pair_leverage[{std::min(m.i, m.j), std::max(m.i, m.j)}] += lev[k];
  }
  for (const auto& [key, h] : pair_leverage) {
    if (1.0 - h < options.min_redundancy) {
      const auto& o = outliers.front();
      for (int a : {o.first, o.second}) grow_anchor(static_cast<std::size_t>(a), worst_outlier[static_cast<std::size_t>(a)]);
      return "ambiguous outlier: the range " + std::to_string(anchors[static_cast<std::size_t>(o.first)].id) + "-" +
             std::to_string(anchors[static_cast<std::size_t>(o.second)].id) +
             " disagrees with the others (NLOS?) but the network has too few redundant ranges to tell which "
             "range is wrong (pair " + std::to_string(anchors[static_cast<std::size_t>(key.first)].id) + "-" +
             std::to_string(anchors[static_cast<std::size_t>(key.second)].id) +
             " is unchecked); add anchors or ranges";
    }
  }
  return {};
}

double Calibrator::Impl::discounted_fraction(const Problem& p, const LossSpec& loss, const Eigen::VectorXd& xv) {
  residuals_m(p, xv, res, solver);
  std::size_t k = 0;
  for (std::size_t m = 0; m < res.size(); ++m)
    if (is_discounted(loss, res[m] / set.list[m].sigma)) ++k;
  return res.empty() ? 0.0 : static_cast<double>(k) / static_cast<double>(res.size());
}

bool Calibrator::Impl::start_from_mds(const std::vector<AnchorSpec>& anchors, const Problem& p, Eigen::VectorXd& out,
                                      std::string& reason) {
  double extent = 0.0;
  if (!mds_configuration(anchors, frame.dims, set, mds, config, extent, reason)) return false;
  const bool frame_from_anchors = frame.kind != FrameKind::Pinned;
  if (frame_from_anchors && extent < options.min_extent_m) {
    reason = std::string("degenerate geometry: the anchors are ") + (frame.dims == 2 ? "collinear" : "coplanar") +
             " (RMS distance from their best " + (frame.dims == 2 ? "line " : "plane ") + fmt_m(extent) +
             ", below min_extent_m " + fmt_m(options.min_extent_m) + ")";
    return false;
  }
  align_to_frame(frame, anchors, config, prev.empty() ? nullptr : &prev);
  to_params(frame, p, config, nullptr, out);
  return true;
}

Result Calibrator::Impl::run(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                             const std::vector<AnchorPosition>* previous) {
  Result out;
  std::string reason = validate_options(options);
  if (!reason.empty()) return refuse(out, reason);
  const int dims = options.dimensions;
  const bool robust = options.method == Method::Robust;
  const std::size_t n = anchors.size();
  const std::size_t min_anchors = dims == 2 ? 3 : 4;
  if (n < min_anchors)
    return refuse(out, "too few anchors: a " + std::to_string(dims) + "-D calibration needs at least " +
                           std::to_string(min_anchors) + ", got " + std::to_string(n));
  for (const auto& a : anchors) {
    if ((a.height && !std::isfinite(*a.height)) || (a.position && !a.position->allFinite()))
      return refuse(out, "anchor " + std::to_string(a.id) + " has a non-finite height or position");
  }
  if (!build_frame(anchors, dims, frame, reason)) return refuse(out, reason);
  ambiguity.clear();
  growth.assign(n, Eigen::Matrix3d::Zero());
  if (!clean_ranges(anchors, ranges, options.max_range_m, set, reason)) return refuse(out, reason);
  out.input = set.counts;
  if (set.list.empty())
    return refuse(out, "no usable ranges: received " + std::to_string(set.counts.received) + drop_summary(set.counts));
  if (robust) assign_robust_sigmas(set, options);
  else assign_unit_sigmas(set);
  GraphStats stats;
  if (!check_graph(anchors, frame, set, stats, reason)) return refuse(out, reason + drop_summary(set.counts));
  if (!generically_rigid(frame, set))
    return refuse(out, "the range graph is not rigid: some anchors can move together while keeping every range "
                       "(" + std::to_string(stats.constraining_pairs) + " pairs for " + std::to_string(frame.nfree) +
                       " free coordinates); add ranges between the groups" + drop_summary(set.counts));
  if (set.counts.dropped_invalid + set.counts.dropped_unknown_id + set.counts.dropped_self > 0)
    out.notes.push_back("input" + drop_summary(set.counts));

  bool with_bias = false;
  if (options.estimate_bias) {
    if (!robust) {
      out.notes.push_back("estimate_bias ignored: the Paper method has no bias term");
    } else if (stats.unique_pairs <= frame.nfree + 1) {
      out.notes.push_back("estimate_bias ignored: the network cannot determine a range bias (" +
                          std::to_string(stats.unique_pairs) + " ranged pairs do not exceed the " +
                          std::to_string(frame.nfree) + " free coordinates + 1)");
    } else {
      with_bias = true;
    }
  }

  // Previous map, by index.
  prev.clear();
  bool prev_complete = false;
  if (previous && robust) {
    std::unordered_map<std::uint16_t, Eigen::Vector3d> by_id;
    for (const auto& p : *previous)
      if (p.position.allFinite()) by_id[p.id] = p.position;
    prev.assign(n, std::nullopt);
    std::size_t found = 0;
    for (std::size_t i = 0; i < n; ++i) {
      auto it = by_id.find(anchors[i].id);
      if (it != by_id.end()) {
        prev[i] = it->second;
        ++found;
      }
    }
    if (found == 0) prev.clear();
    prev_complete = found == n;
  } else if (previous) {
    out.notes.push_back("previous map ignored by the Paper method");
  }

  const Problem problem{&frame, &set.list, with_bias, with_bias ? options.offset_sigma_m : 0.0};
  const LossSpec huber{Loss::Huber, options.loss == Loss::Huber ? options.loss_scale : options.warm_start_scale,
                       options.nlos_one_sided};
  const LossSpec final_loss{options.loss, options.loss_scale, options.nlos_one_sided};

  if (robust) {
    bool from_previous = false;
    if (prev_complete) {
      config.resize(n);
      for (std::size_t i = 0; i < n; ++i) config[i] = *prev[i];
      align_to_frame(frame, anchors, config, &prev);
      to_params(frame, problem, config, nullptr, x);
      from_previous = true;
    } else if (!start_from_mds(anchors, problem, x, reason)) {
      return refuse(out, reason);
    }
    auto solve_stages = [&](Eigen::VectorXd& xv, int& iterations, bool& singular) {
      singular = false;
      if (final_loss.kind != Loss::Trivial) {
        // Clean rounds: plain least squares converges in a few Gauss-Newton steps, and when it
        // leaves no clear outlier the final loss (quadratic inside its scale) only confirms it.
        x_start = xv;
        const SolveReport r0 = solve_lm(problem, LossSpec{}, options.max_iterations, xv, solver);
        iterations += r0.iterations;
        if (!r0.singular && !any_clear_outlier(problem, final_loss, xv)) {
          const SolveReport rf = solve_lm(problem, final_loss, options.max_iterations, xv, solver);
          iterations += rf.iterations;
          singular = rf.singular;
          return rf.cost;
        }
        xv = x_start;  // outliers: back to the start, through the Huber stage
      }
      SolveReport r1;
      if (final_loss.kind != Loss::Trivial) r1 = solve_lm(problem, huber, options.max_iterations, xv, solver);
      iterations += r1.iterations;
      singular |= r1.singular;
      if (final_loss.kind != Loss::Huber) {
        const SolveReport r2 = solve_lm(problem, final_loss, options.max_iterations, xv, solver);
        iterations += r2.iterations;
        singular |= r2.singular;
        return r2.cost;
      }
      return r1.cost;
    };
    bool singular = false;
    double cost = solve_stages(x, out.iterations, singular);
    if (from_previous && (singular || discounted_fraction(problem, final_loss, x) > 0.25)) {
      // The previous map may be too far from the anchors' new places: try the MDS start as well.
      Eigen::VectorXd x_mds;
      if (start_from_mds(anchors, problem, x_mds, reason)) {
        bool singular_alt = false;
        const double cost_alt = solve_stages(x_mds, out.iterations, singular_alt);
        if (!singular_alt && (singular || cost_alt < cost)) {
          x.swap(x_mds);
          cost = cost_alt;
          singular = false;
          out.notes.push_back("the previous map was a poor start; solved from MDS instead");
        }
      }
    }
    // Clear outliers (NLOS) may have bent the start: escape single stuck anchors, and try the
    // consensus start as well. Clean rounds skip both.
    if (!singular && final_loss.kind != Loss::Trivial && any_clear_outlier(problem, final_loss, x)) {
      // Choosing by counting consistent ranges needs every anchor over-determined even after one
      // of its pairs is dropped (dims + 2 pairs); below that (4 anchors in 2-D) dropping any one
      // pair explains the round, so the best consensus start is refined with the final loss and
      // kept when its robust cost is lower.
      std::vector<int> degree(n, 0);
      {
        std::map<std::pair<int, int>, char> pairs;
        for (const auto& m : set.list) pairs[{std::min(m.i, m.j), std::max(m.i, m.j)}] = 1;
        for (const auto& kv : pairs) {
          ++degree[static_cast<std::size_t>(kv.first.first)];
          ++degree[static_cast<std::size_t>(kv.first.second)];
        }
      }
      const bool by_consensus = *std::min_element(degree.begin(), degree.end()) >= dims + 2;
      escape_local_minima(anchors, problem, final_loss, x, out.iterations, by_consensus);
      // Some ranges disagree: NLOS may have bent the start. Try the consensus start as well.
      const double bias = with_bias ? x(problem.bias_index()) : 0.0;
      const Eigen::VectorXd x_before = x;  // the consensus starts take its bias and offsets
      const double tol = consensus_tolerance();
      const int bases = n <= 16 ? 8 : 3;
      if (!by_consensus && consensus_configurations(anchors, dims, set, bias, tol, bases, configs)) {
        auto& cfg = configs.front();
        align_to_frame(frame, anchors, cfg, prev.empty() ? nullptr : &prev);
        to_params(frame, problem, cfg, &x_before, x_cons);
        const SolveReport rc = solve_lm(problem, final_loss, options.max_iterations, x_cons, solver);
        out.iterations += rc.iterations;
        if (!rc.singular) {
          escape_local_minima(anchors, problem, final_loss, x_cons, out.iterations, false);
          if (robust_cost(problem, final_loss, x_cons, solver) < robust_cost(problem, final_loss, x, solver) - 1e-9)
            x.swap(x_cons);
        }
      } else if (by_consensus && consensus_configurations(anchors, dims, set, bias, tol, bases, configs)) {
        // Each base's configuration is a candidate outlier set: refine each, keep the one that
        // explains the most ranges (consensus cost), the current solution included.
        const LossSpec bounded{Loss::Bounded, final_loss.scale, final_loss.one_sided};
        if (final_loss.kind != Loss::Bounded) {
          // The Cauchy tail still pulls: along a weak direction of the geometry a few NLOS ranges
          // can drag anchors metres. Refine the candidates with a tail that does not pull.
          x_cons = x;
          const SolveReport rb = solve_lm(problem, bounded, options.max_iterations, x_cons, solver);
          out.iterations += rb.iterations;
          if (!rb.singular && consensus_cost(problem, final_loss, x_cons, solver) < consensus_cost(problem, final_loss, x, solver))
            x.swap(x_cons);
        }
        double best = consensus_cost(problem, final_loss, x, solver);
        candidates.clear();
        candidates.emplace_back(best, x);
        starts.clear();
        for (auto& cfg : configs) {
          align_to_frame(frame, anchors, cfg, prev.empty() ? nullptr : &prev);
          to_params(frame, problem, cfg, &x_before, x_cons);
          // Bases often grow the same configuration: refine each distinct one once.
          bool seen = false;
          for (const auto& s0 : starts) seen = seen || (s0 - x_cons).lpNorm<Eigen::Infinity>() < tol;
          if (seen) continue;
          starts.push_back(x_cons);
          // Already near a consensus: no Huber stage (it would let the NLOS ranges pull it back).
          const SolveReport rc = solve_lm(problem, bounded, options.max_iterations, x_cons, solver);
          out.iterations += rc.iterations;
          if (rc.singular) continue;
          escape_local_minima(anchors, problem, bounded, x_cons, out.iterations, true);
          const double c = consensus_cost(problem, final_loss, x_cons, solver);
          candidates.emplace_back(c, x_cons);
          if (c < best - 1e-9) {
            best = c;
            x.swap(x_cons);
          }
        }
        const std::string why = rival_map(anchors, problem, final_loss, x, best, 2.0 * tol);
        if (!why.empty() && note_ambiguity(why)) return refuse(out, why);
      }
    }
    if (singular) return refuse(out, "degenerate geometry: the normal equations are singular at the solution");
  } else {
    if (!paper_configuration(anchors, dims, set, config, reason)) return refuse(out, reason);
    align_to_frame(frame, anchors, config, nullptr);
    project(frame, config, x);
    const PaperSolveReport pr = solve_paper_ceres(frame, set.list, options.max_iterations, x);
    out.iterations = pr.iterations;
    if (!pr.usable) return refuse(out, "the least-squares solve failed: " + pr.message);
  }

  // Discrete symmetries (mirror image, half turns) of the frame.
  positions_of(frame, x.head(frame.nfree), positions);
  out.chirality_from_previous = normalize(frame, positions, prev.empty() ? nullptr : &prev);
  {
    Eigen::VectorXd q;
    project(frame, positions, q);
    x.head(frame.nfree) = q;
  }

  if (frame.kind != FrameKind::Pinned) {
    const double extent = weakest_extent(positions, dims);
    if (extent < options.min_extent_m)
      return refuse(out, std::string("degenerate geometry: the anchors are ") + (dims == 2 ? "collinear" : "coplanar") +
                             " (RMS distance from their best " + (dims == 2 ? "line " : "plane ") + fmt_m(extent) +
                             ", below min_extent_m " + fmt_m(options.min_extent_m) + ")");
  }

  // Residuals and what the loss discounted.
  const LossSpec used_loss = robust ? final_loss : LossSpec{};
  residuals_m(problem, x, res, solver);
  double ss_kept = 0.0, ss_all = 0.0, ss_white = 0.0;
  std::size_t kept = 0, discounted = 0;
  std::map<std::pair<int, int>, double> worst;
  for (std::size_t k = 0; k < res.size(); ++k) {
    const Measurement& m = set.list[k];
    const double r = res[k];
    ss_all += r * r;
    if (is_discounted(used_loss, r / m.sigma)) {
      ++discounted;
      const auto key = std::make_pair(std::min(m.i, m.j), std::max(m.i, m.j));
      auto it = worst.find(key);
      if (it == worst.end() || std::abs(r) > std::abs(it->second)) worst[key] = r;
    } else {
      ++kept;
      ss_kept += r * r;
      ss_white += (r / m.sigma) * (r / m.sigma);
    }
  }
  out.residual_rms_all_m = std::sqrt(ss_all / static_cast<double>(res.size()));
  out.residual_rms_m = kept ? std::sqrt(ss_kept / static_cast<double>(kept)) : 0.0;
  const double frac = static_cast<double>(discounted) / static_cast<double>(res.size());
  if (robust && frac > options.max_discounted_fraction)
    return refuse(out, "too many inconsistent ranges: the robust loss discounted " + std::to_string(discounted) +
                           " of " + std::to_string(res.size()) + " (max_discounted_fraction " +
                           std::to_string(options.max_discounted_fraction) + ")");
  for (const auto& [key, r] : worst)
    out.discounted.push_back({anchors[static_cast<std::size_t>(key.first)].id,
                              anchors[static_cast<std::size_t>(key.second)].id, r});

  // Covariance from the information matrix over the free coordinates (and bias).
  const int np = problem.size();
  Eigen::MatrixXd cov;
  if (np > 0) {
    normal_equations(problem, used_loss, WeightMode::Information, x, solver);
    solver.llt.compute(solver.h.selfadjointView<Eigen::Lower>());
    if (solver.llt.info() != Eigen::Success) {
      return refuse(out, "degenerate geometry: the anchor positions are not determined by the ranges "
                         "(collinear/coplanar anchors or the ranges the loss kept are not rigid)");
    }
    cov = solver.llt.solve(Eigen::MatrixXd::Identity(np, np));
    if (robust && ambiguity.empty()) {
      const std::string why = ambiguous_outlier(anchors, problem, used_loss, x, cov);
      if (!why.empty() && note_ambiguity(why)) return refuse(out, why);
    }
    const bool posterior = !robust || !set.any_stddev_known;
    if (posterior) {
      const double dof = static_cast<double>(kept) - static_cast<double>(np);
      double factor;
      if (dof > 0.0) factor = ss_white / dof;
      else factor = robust ? 1.0 : options.default_sigma_m * options.default_sigma_m;
      cov *= factor;
    }
  }
  out.anchors.resize(n);
  double worst_sigma = 0.0;
  std::size_t worst_anchor = 0;
  for (std::size_t i = 0; i < n; ++i) {
    AnchorEstimate& e = out.anchors[i];
    const AnchorParam& a = frame.params[i];
    e.id = anchors[i].id;
    e.is_fixed = anchors[i].fixed;
    e.position = positions[i];
    e.covariance.setZero();
    for (int r = 0; r < a.nfree; ++r)
      for (int c = 0; c < a.nfree; ++c)
        e.covariance += cov(a.offset + r, a.offset + c) * a.basis.col(r) * a.basis.col(c).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(e.covariance, Eigen::EigenvaluesOnly);
    const double s = std::sqrt(std::max(es.eigenvalues()(2), 0.0));
    if (!(s <= worst_sigma)) {
      worst_sigma = s;
      worst_anchor = i;
    }
  }
  if (!(worst_sigma <= options.max_position_sigma_m))
    return refuse(out, "degenerate geometry: anchor " + std::to_string(anchors[worst_anchor].id) +
                           " is determined only to +-" + fmt_m(worst_sigma) + " (max_position_sigma_m " +
                           fmt_m(options.max_position_sigma_m) + ")");
  if (with_bias) report_offsets(problem, x, cov, out);
  grow_for_ambiguity(anchors, out);
  out.ok = true;
  return out;
}

// The devices' range offsets: device i adds b / 2 + d_i to every range it takes part in (b the
// common bias, d_i its own share; d = 0 without per-device offsets), with the variance of that sum.
void Calibrator::Impl::report_offsets(const Problem& p, const Eigen::VectorXd& xv, const Eigen::MatrixXd& cov,
                                      Result& out) const {
  const int b = p.bias_index();
  out.bias_estimated = true;
  out.bias_m = xv(b);
  out.bias_stddev_m = std::sqrt(std::max(cov(b, b), 0.0));
  for (int i = 0; i < p.anchors(); ++i) {
    AnchorEstimate& e = out.anchors[static_cast<std::size_t>(i)];
    e.range_offset = 0.5 * xv(b);
    double var = 0.25 * cov(b, b);
    if (p.with_offsets()) {
      const int k = p.offset_index(i);
      e.range_offset += xv(k);
      var += cov(k, k) + cov(b, k);
    }
    e.range_offset_variance = std::max(var, 1e-12);
  }
}

// Outliers the round suspects but cannot locate: the map is published, with each suspect
// anchor's covariance grown by the alternative placement (rival map) or by the size of the
// disagreement (an unchecked outlier), and a note that names them.
void Calibrator::Impl::grow_for_ambiguity(const std::vector<AnchorSpec>& anchors, Result& out) const {
  if (ambiguity.empty()) return;
  std::string who;
  for (std::size_t i = 0; i < growth.size() && i < out.anchors.size(); ++i) {
    if (growth[i].trace() <= 0.0) continue;
    out.anchors[i].covariance += growth[i];
    who += (who.empty() ? "" : ", ") + std::to_string(anchors[i].id) + " (+-" + fmt_m(std::sqrt(growth[i].trace())) + ")";
  }
  out.notes.push_back(ambiguity + (who.empty() ? "" : "; covariance grown for anchor(s) " + who));
}

Calibrator::Calibrator(Options options) : impl_(std::make_unique<Impl>()) { impl_->options = options; }
Calibrator::~Calibrator() = default;
Calibrator::Calibrator(Calibrator&&) noexcept = default;
Calibrator& Calibrator::operator=(Calibrator&&) noexcept = default;

const Options& Calibrator::options() const { return impl_->options; }
void Calibrator::set_options(const Options& options) { impl_->options = options; }

Result Calibrator::calibrate(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                             const std::vector<AnchorPosition>* previous) {
  return impl_->run(anchors, ranges, previous);
}

Result calibrate(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                 const Options& options, const std::vector<AnchorPosition>* previous) {
  Calibrator c(options);
  return c.calibrate(anchors, ranges, previous);
}

}  // namespace uwb::calibration
