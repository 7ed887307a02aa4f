// Seeded Monte-Carlo runs of the calibrator against ground truth and the Cramer-Rao bound.
#pragma once

#include "range_simulation.hpp"
#include "uwb/calibration/calibrator.hpp"
#include "uwb/calibration/crlb.hpp"
#include "uwb/calibration/map_frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

namespace uwb::calibration::sim {

enum class Layout { Square, Random };

struct Case {
  int anchors = 4;
  Layout layout = Layout::Square;
  int trials = 1000;
  NoiseModel noise;
  std::uint32_t seed = 1;
  double side_m = 20.0;
  double z_max_m = 0.0;  // random layouts: heights U(0, z_max)
  int dimensions = 2;
  std::vector<int> fixed;     // indices of anchors given as fixed at their true position
  bool give_heights = false;  // tell each anchor its true z as its height
  bool others_beside_fixed = false;  // random layouts: every non-fixed anchor at least 1 m to the
                                     // positive side of the fixed anchors' line (2-D) / plane (3-D),
                                     // the contract's premise for its mirror rule
};

inline bool beside_fixed(const Case& c, const std::vector<Eigen::Vector3d>& p) {
  if (!c.others_beside_fixed) return true;
  const Eigen::Vector3d a = p[static_cast<std::size_t>(c.fixed[0])], b = p[static_cast<std::size_t>(c.fixed[1])];
  Eigen::Vector3d n;
  if (c.dimensions == 2) {
    const Eigen::Vector3d u = (b - a).normalized();
    n = Eigen::Vector3d(-u.y(), u.x(), 0.0);
  } else {
    n = (b - a).cross(p[static_cast<std::size_t>(c.fixed[2])] - a).normalized();
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::find(c.fixed.begin(), c.fixed.end(), static_cast<int>(i)) != c.fixed.end()) continue;
    if (n.dot(p[i] - a) < 1.0) return false;
  }
  return true;
}

inline void configure(const Case& c, const std::vector<Eigen::Vector3d>& truth, std::vector<AnchorSpec>& anchors) {
  for (int i : c.fixed) {
    anchors[static_cast<std::size_t>(i)].fixed = true;
    anchors[static_cast<std::size_t>(i)].position = truth[static_cast<std::size_t>(i)];
  }
  if (c.give_heights)
    for (std::size_t i = 0; i < anchors.size(); ++i) anchors[i].height = truth[i].z();
}

struct Outcome {
  int solved = 0;
  int refused = 0;
  double sum_sq_error = 0.0;  // over solved trials, map frame
  double sum_crlb = 0.0;      // outlier-free bound, same trials
  double sum_bias = 0.0;
  double sum_sq_bias_error = 0.0;
  double sum_bias_crlb = 0.0;
  int nlos_pairs = 0;
  int nlos_flagged = 0;       // NLOS pairs the loss discounted
  int refused_ambiguous = 0;  // refusals naming an ambiguous (unlocatable) outlier
  double sum_reported_trace = 0.0;  // trace of the reported covariances
  // Against the bound of the ranges without the NLOS pairs (what an estimator told which pairs are
  // NLOS, and dropping them, could reach at best), over the solved NLOS trials where that bound
  // exists (the rest of the graph rigid):
  int nlos_free_trials = 0;
  double sum_sq_error_nlos_free = 0.0;
  double sum_crlb_nlos_free = 0.0;
  int gross = 0;  // ... trials with a squared error above 9 times that bound (3 sigma)
  // Rounds published with an "ambiguous outlier" note (outliers suspected, not located), and how
  // many of them have every anchor's error within 3 sigma of its reported (grown) covariance; the
  // others' error against the outlier-free bound.
  int flagged = 0;
  int flagged_covered = 0;
  double sum_sq_error_unflagged = 0.0;
  double sum_crlb_unflagged = 0.0;
  double unflagged_ratio() const { return std::sqrt(sum_sq_error_unflagged / sum_crlb_unflagged); }
  double nlos_free_ratio() const { return std::sqrt(sum_sq_error_nlos_free / sum_crlb_nlos_free); }
  std::string first_refusal;
  double ratio() const { return std::sqrt(sum_sq_error / sum_crlb); }
  double rmse_per_anchor(int n) const { return std::sqrt(sum_sq_error / (solved * n)); }
  double crlb_per_anchor(int n) const { return std::sqrt(sum_crlb / (solved * n)); }
};

inline bool is_nlos_pair(const Round& round, std::uint16_t a, std::uint16_t b) {
  for (const auto& p : round.nlos_pairs)
    if ((p.first == a && p.second == b) || (p.first == b && p.second == a)) return true;
  return false;
}

// Every anchor's error within 3 sigma of its reported covariance (|e|^2 <= 9 trace).
inline bool covered(const Result& r, const std::vector<Eigen::Vector3d>& truth_frame) {
  for (std::size_t i = 0; i < truth_frame.size(); ++i)
    if ((r.anchors[i].position - truth_frame[i]).squaredNorm() > 9.0 * r.anchors[i].covariance.trace()) return false;
  return true;
}

inline bool flagged_ambiguous(const Result& r) {
  for (const auto& n : r.notes)
    if (n.find("ambiguous outlier") != std::string::npos) return true;
  return false;
}

inline void add_nlos_free(const std::vector<AnchorSpec>& anchors, const std::vector<Eigen::Vector3d>& truth,
                          const std::vector<RangeSigma>& sigmas, const Round& round, int dims, const Options& options,
                          double e, Outcome& out) {  // e: the trial's squared error
  std::vector<RangeSigma> kept;
  for (const auto& s : sigmas)
    if (!is_nlos_pair(round, s.from, s.to)) kept.push_back(s);
  const CrlbResult b = crlb(anchors, truth, kept, dims, options.estimate_bias);
  if (!b.ok) return;
  ++out.nlos_free_trials;
  out.sum_sq_error_nlos_free += e;
  out.sum_crlb_nlos_free += b.trace_m2;
  if (e > 9.0 * b.trace_m2) ++out.gross;
}

inline Outcome run_case(const Case& c, const Options& options) {
  std::mt19937_64 rng(c.seed);
  auto anchors = anchor_specs(static_cast<std::size_t>(c.anchors));
  const auto sigmas = round_sigmas(anchors, c.noise);
  Calibrator calibrator(options);
  Outcome out;
  std::vector<Eigen::Vector3d> truth, truth_frame;
  CrlbResult bound;
  if (c.layout == Layout::Square) {
    truth = square_layout(c.anchors, c.side_m);
    configure(c, truth, anchors);
    truth_frame = to_map_frame(anchors, truth, c.dimensions);
    bound = crlb(anchors, truth, sigmas, c.dimensions, options.estimate_bias);
  }
  for (int t = 0; t < c.trials; ++t) {
    if (c.layout == Layout::Random) {
      do {
        truth = random_layout(c.anchors, c.side_m, rng, 2.0, 2.0, c.z_max_m, c.dimensions == 3 ? 2.0 : 0.0);
      } while (!beside_fixed(c, truth));
      configure(c, truth, anchors);
      truth_frame = to_map_frame(anchors, truth, c.dimensions);
      bound = crlb(anchors, truth, sigmas, c.dimensions, options.estimate_bias);
    }
    const Round round = simulate_round(anchors, truth, c.noise, rng);
    const Result r = calibrator.calibrate(anchors, round.ranges);
    if (!r.ok) {
      ++out.refused;
      if (r.reason.find("ambiguous outlier") != std::string::npos) ++out.refused_ambiguous;
      if (out.first_refusal.empty()) out.first_refusal = r.reason;
      continue;
    }
    ++out.solved;
    const double e = squared_error(r, truth_frame);
    out.sum_sq_error += e;
    out.sum_crlb += bound.trace_m2;
    if (flagged_ambiguous(r)) {
      ++out.flagged;
      out.flagged_covered += covered(r, truth_frame);
    } else {
      out.sum_sq_error_unflagged += e;
      out.sum_crlb_unflagged += bound.trace_m2;
    }
    for (const auto& a : r.anchors) out.sum_reported_trace += a.covariance.trace();
    if (r.bias_estimated) {
      out.sum_bias += r.bias_m;
      out.sum_sq_bias_error += (r.bias_m - c.noise.bias_m) * (r.bias_m - c.noise.bias_m);
      out.sum_bias_crlb += bound.bias_variance_m2;
    }
    if (!round.nlos_pairs.empty()) add_nlos_free(anchors, truth, sigmas, round, c.dimensions, options, e, out);
    out.nlos_pairs += static_cast<int>(round.nlos_pairs.size());
    for (const auto& d : r.discounted) out.nlos_flagged += is_nlos_pair(round, d.from, d.to);
  }
  return out;
}

inline void print_outcome(const char* label, const Case& c, const Outcome& o) {
  std::printf("[ MC ] %-28s n=%2d %-6s trials=%d solved=%d refused=%d RMSE/anchor=%.4f m  sqrt(CRLB)/anchor=%.4f m  ratio=%.3f",
              label, c.anchors, c.layout == Layout::Square ? "square" : "random", c.trials, o.solved, o.refused,
              o.rmse_per_anchor(c.anchors), o.crlb_per_anchor(c.anchors), o.ratio());
  if (o.nlos_pairs) std::printf("  NLOS pairs discounted %d/%d", o.nlos_flagged, o.nlos_pairs);
  if (o.flagged)
    std::printf("  flagged ambiguous %d (within 3 sigma of their grown covariance %d), the others at ratio=%.3f",
                o.flagged, o.flagged_covered, o.unflagged_ratio());
  if (o.nlos_free_trials)
    std::printf("  against the NLOS-free bound (%d trials): ratio=%.3f, %d beyond 3 sigma", o.nlos_free_trials,
                o.nlos_free_ratio(), o.gross);
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace uwb::calibration::sim
