// The prepare stage (validation, frame, clean ranges, sigmas, graph checks, the bias decision,
// the previous map by index) and the Paper method's solve.
#include "calibrator_impl.hpp"

#include "paper_solver.hpp"

#include <cmath>
#include <unordered_map>

namespace uwb::calibration {

using namespace detail;

namespace {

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

std::string validate_anchors(const std::vector<AnchorSpec>& anchors, int dims) {
  const std::size_t min_anchors = dims == 2 ? 3 : 4;
  if (anchors.size() < min_anchors)
    return "too few anchors: a " + std::to_string(dims) + "-D calibration needs at least " +
           std::to_string(min_anchors) + ", got " + std::to_string(anchors.size());
  for (const auto& a : anchors) {
    if ((a.height && !std::isfinite(*a.height)) || (a.position && !a.position->allFinite()))
      return "anchor " + std::to_string(a.id) + " has a non-finite height or position";
  }
  return {};
}

}  // namespace

bool Calibrator::Impl::prepare(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                               const std::vector<AnchorPosition>* previous, Result& out, std::string& reason) {
  reason = validate_options(options);
  if (reason.empty()) reason = validate_anchors(anchors, options.dimensions);
  if (!reason.empty()) return false;
  FrameModel& frame = round.frame;
  MeasurementSet& set = round.set;
  if (!build_frame(anchors, options.dimensions, frame, reason)) return false;
  ambiguity.why.clear();
  ambiguity.growth.assign(anchors.size(), Eigen::Matrix3d::Zero());
  if (!clean_ranges(anchors, ranges, options.max_range_m, set, reason)) return false;
  out.input = set.counts;
  if (set.list.empty()) {
    reason = "no usable ranges: received " + std::to_string(set.counts.received) + drop_summary(set.counts);
    return false;
  }
  if (options.method == Method::Robust) assign_robust_sigmas(set, options);
  else assign_unit_sigmas(set);
  if (!check_graph(anchors, frame, set, round.stats, reason)) {
    reason += drop_summary(set.counts);
    return false;
  }
  if (!generically_rigid(frame, set)) {
    reason = "the range graph is not rigid: some anchors can move together while keeping every range (" +
             std::to_string(round.stats.constraining_pairs) + " pairs for " + std::to_string(frame.nfree) +
             " free coordinates); add ranges between the groups" + drop_summary(set.counts);
    return false;
  }
  if (set.counts.dropped_invalid + set.counts.dropped_unknown_id + set.counts.dropped_self > 0)
    out.notes.push_back("input" + drop_summary(set.counts));
  decide_bias(out);
  index_previous(anchors, previous, out);
  return true;
}

// The common bias (and with it the devices' offsets) only where the network determines it.
void Calibrator::Impl::decide_bias(Result& out) {
  round.with_bias = false;
  if (!options.estimate_bias) return;
  if (options.method != Method::Robust) {
    out.notes.push_back("estimate_bias ignored: the Paper method has no bias term");
  } else if (round.stats.unique_pairs <= round.frame.nfree + 1) {
    out.notes.push_back("estimate_bias ignored: the network cannot determine a range bias (" +
                        std::to_string(round.stats.unique_pairs) + " ranged pairs do not exceed the " +
                        std::to_string(round.frame.nfree) + " free coordinates + 1)");
  } else {
    round.with_bias = true;
  }
}

void Calibrator::Impl::index_previous(const std::vector<AnchorSpec>& anchors,
                                      const std::vector<AnchorPosition>* previous, Result& out) {
  round.prev.clear();
  round.prev_complete = false;
  if (!previous) return;
  if (options.method != Method::Robust) {
    out.notes.push_back("previous map ignored by the Paper method");
    return;
  }
  std::unordered_map<std::uint16_t, Eigen::Vector3d> by_id;
  for (const auto& p : *previous)
    if (p.position.allFinite()) by_id[p.id] = p.position;
  round.prev.assign(anchors.size(), std::nullopt);
  std::size_t found = 0;
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    auto it = by_id.find(anchors[i].id);
    if (it != by_id.end()) {
      round.prev[i] = it->second;
      ++found;
    }
  }
  if (found == 0) round.prev.clear();
  round.prev_complete = found == anchors.size();
}

Problem Calibrator::Impl::problem() const {
  return Problem{&round.frame, &round.set.list, round.with_bias, round.with_bias ? options.offset_sigma_m : 0.0,
                 &round.carried};
}

bool Calibrator::Impl::paper_solve(const std::vector<AnchorSpec>& anchors, Result& out, std::string& reason) {
  if (!paper_start(anchors, options.dimensions, round.set, search.start_points, reason)) return false;
  align_to_frame(round.frame, anchors, search.start_points, nullptr);
  project(round.frame, search.start_points, summary.x);
  const PaperSolveReport pr = solve_paper_ceres(round.frame, round.set.list, options.max_iterations, summary.x);
  out.iterations = pr.iterations;
  if (!pr.usable) reason = "the least-squares solve failed: " + pr.message;
  return pr.usable;
}

}  // namespace uwb::calibration
