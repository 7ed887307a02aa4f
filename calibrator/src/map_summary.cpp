// The summary stage: the frame's discrete symmetries and the geometry check, the residuals and
// what the loss discounted, the covariance, and the anchors' estimates with their range offsets.
#include "calibrator_impl.hpp"

#include "geometry_checks.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>

namespace uwb::calibration {

using namespace detail;

// Mirror image and half turns of the frame (the previous map decides them where it can), then
// the extent of the anchors: a map of collinear (2-D) or coplanar (3-D) anchors is refused.
bool Calibrator::Impl::normalise_and_check(Result& out, std::string& reason) {
  const FrameModel& frame = round.frame;
  Eigen::VectorXd& x = summary.x;
  auto& positions = summary.positions;
  positions_of(frame, x.head(frame.nfree), positions);
  out.chirality_from_previous = normalize(frame, positions, round.previous());
  Eigen::VectorXd q;
  project(frame, positions, q);
  x.head(frame.nfree) = q;
  if (frame.kind == FrameKind::Pinned) return true;
  const double extent = weakest_extent(positions, frame.dims);
  if (extent >= options.min_extent_m) return true;
  return refuse_flat(extent, reason);
}

// Residual RMS over the kept and over all ranges, the discounted pairs (the worst range of each),
// and the refusal when the loss discounted more than max_discounted_fraction of the ranges.
bool Calibrator::Impl::summarize_residuals(const std::vector<AnchorSpec>& anchors, const Problem& p,
                                           const LossSpec& used_loss, Result& out, std::string& reason) {
  auto& res = search.res;
  residuals_m(p, summary.x, res, search.solver);
  double ss_kept = 0.0, ss_all = 0.0;
  std::size_t discounted = 0;
  summary.kept = 0;
  summary.ss_white = 0.0;
  std::map<std::pair<int, int>, double> worst;
  for (std::size_t k = 0; k < res.size(); ++k) {
    const Measurement& m = round.set.list[k];
    const double r = res[k];
    ss_all += r * r;
    if (is_discounted(used_loss, r / m.sigma)) {
      ++discounted;
      const auto key = std::make_pair(std::min(m.i, m.j), std::max(m.i, m.j));
      auto it = worst.find(key);
      if (it == worst.end() || std::abs(r) > std::abs(it->second)) worst[key] = r;
    } else {
      ++summary.kept;
      ss_kept += r * r;
      summary.ss_white += (r / m.sigma) * (r / m.sigma);
    }
  }
  out.residual_rms_all_m = std::sqrt(ss_all / static_cast<double>(res.size()));
  out.residual_rms_m = summary.kept ? std::sqrt(ss_kept / static_cast<double>(summary.kept)) : 0.0;
  const double frac = static_cast<double>(discounted) / static_cast<double>(res.size());
  if (options.method == Method::Robust && frac > options.max_discounted_fraction) {
    reason = "too many inconsistent ranges: the robust loss discounted " + std::to_string(discounted) + " of " +
             std::to_string(res.size()) + " (max_discounted_fraction " +
             std::to_string(options.max_discounted_fraction) + ")";
    return false;
  }
  for (const auto& [key, r] : worst)
    out.discounted.push_back({anchors[static_cast<std::size_t>(key.first)].id,
                              anchors[static_cast<std::size_t>(key.second)].id, r});
  return true;
}

// The inverse of the observed information over the free coordinates (and bias, offsets); scaled
// by the whitened residuals where the sigmas are not known from the ranges' SDs. The ambiguity
// check needs it (leverages), so it runs here.
bool Calibrator::Impl::covariance(const std::vector<AnchorSpec>& anchors, const Problem& p,
                                  const LossSpec& used_loss, std::string& reason) {
  const int np = p.size();
  Eigen::MatrixXd& cov = summary.cov;
  cov.resize(0, 0);
  if (np == 0) return true;
  auto& solver = search.solver;
  normal_equations(p, used_loss, WeightMode::Information, summary.x, solver);
  solver.llt.compute(solver.h.selfadjointView<Eigen::Lower>());
  if (solver.llt.info() != Eigen::Success) {
    reason = "degenerate geometry: the anchor positions are not determined by the ranges "
             "(collinear/coplanar anchors or the ranges the loss kept are not rigid)";
    return false;
  }
  cov = solver.llt.solve(Eigen::MatrixXd::Identity(np, np));
  const bool robust = options.method == Method::Robust;
  if (robust && ambiguity.why.empty()) {
    const std::string why = ambiguous_outlier(anchors, p, used_loss, summary.x, cov);
    if (!why.empty() && note_ambiguity(why)) {
      reason = why;
      return false;
    }
  }
  if (robust && round.set.any_stddev_known) return true;  // the sigmas are the ranges' own
  const double dof = static_cast<double>(summary.kept) - static_cast<double>(np);
  double factor;
  if (dof > 0.0) factor = summary.ss_white / dof;
  else factor = robust ? 1.0 : options.default_sigma_m * options.default_sigma_m;
  cov *= factor;
  return true;
}

// Each anchor's position and covariance (map frame); a map with an anchor less certain than
// max_position_sigma_m is refused.
bool Calibrator::Impl::fill_anchors(const std::vector<AnchorSpec>& anchors, Result& out, std::string& reason) {
  const std::size_t n = anchors.size();
  out.anchors.resize(n);
  double worst_sigma = 0.0;
  std::size_t worst_anchor = 0;
  for (std::size_t i = 0; i < n; ++i) {
    AnchorEstimate& e = out.anchors[i];
    const AnchorParam& a = round.frame.params[i];
    e.id = anchors[i].id;
    e.is_fixed = anchors[i].fixed;
    e.position = summary.positions[i];
    e.covariance.setZero();
    for (int r = 0; r < a.nfree; ++r)
      for (int c = 0; c < a.nfree; ++c)
        e.covariance += summary.cov(a.offset + r, a.offset + c) * a.basis.col(r) * a.basis.col(c).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(e.covariance, Eigen::EigenvaluesOnly);
    const double s = std::sqrt(std::max(es.eigenvalues()(2), 0.0));
    if (!(s <= worst_sigma)) {
      worst_sigma = s;
      worst_anchor = i;
    }
  }
  if (worst_sigma <= options.max_position_sigma_m) return true;
  reason = "degenerate geometry: anchor " + std::to_string(anchors[worst_anchor].id) + " is determined only to +-" +
           fmt_m(worst_sigma) + " (max_position_sigma_m " + fmt_m(options.max_position_sigma_m) + ")";
  return false;
}

// The devices' range offsets: device i adds b / 2 + d_i to every range it takes part in (b the
// common bias, d_i its own share; d = 0 without per-device offsets), with the variance of that sum.
void Calibrator::Impl::report_offsets(const Problem& p, Result& out) const {
  const Eigen::VectorXd& xv = summary.x;
  const Eigen::MatrixXd& cov = summary.cov;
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

// The covariance over [positions, offsets] from the one over x (free coordinates, bias, devices'
// shares): J cov J^T, J the map from x to positions (each anchor's frame basis B_i) and to each
// device's offset (b / 2 + d_i), computed block by block (J is sparse). The diagonal blocks are
// then the anchors' own, which the ambiguity may have grown.
void Calibrator::Impl::fill_joint_covariance(const Problem& p, Result& out) const {
  const int n = p.anchors();
  out.joint_covariance = Eigen::MatrixXd::Zero(4 * n, 4 * n);
  const Eigen::MatrixXd& cov = summary.cov;
  if (cov.rows() != p.size()) return;
  // Row r of J for device i's offset, as (column, weight) pairs.
  const auto offset_row = [&](int i) {
    std::vector<std::pair<int, double>> row;
    if (p.with_bias) row.emplace_back(p.bias_index(), 0.5);
    if (p.with_offsets()) row.emplace_back(p.offset_index(i), 1.0);
    return row;
  };
  for (int i = 0; i < n; ++i) {
    const AnchorParam& a = round.frame.params[static_cast<std::size_t>(i)];
    for (int j = 0; j < n; ++j) {
      const AnchorParam& b = round.frame.params[static_cast<std::size_t>(j)];
      if (a.nfree > 0 && b.nfree > 0)
        out.joint_covariance.block<3, 3>(3 * i, 3 * j) =
            a.basis.leftCols(a.nfree) * cov.block(a.offset, b.offset, a.nfree, b.nfree) * b.basis.leftCols(b.nfree).transpose();
      for (const auto& [c, w] : offset_row(j)) {  // position i with offset j
        if (a.nfree == 0) continue;
        const Eigen::Vector3d v = w * a.basis.leftCols(a.nfree) * cov.block(a.offset, c, a.nfree, 1);
        out.joint_covariance.block<3, 1>(3 * i, 3 * n + j) += v;
        out.joint_covariance.block<1, 3>(3 * n + j, 3 * i) += v.transpose();
      }
      for (const auto& [ci, wi] : offset_row(i))
        for (const auto& [cj, wj] : offset_row(j)) out.joint_covariance(3 * n + i, 3 * n + j) += wi * wj * cov(ci, cj);
    }
  }
  for (int i = 0; i < n; ++i) {
    const AnchorEstimate& e = out.anchors[static_cast<std::size_t>(i)];
    out.joint_covariance.block<3, 3>(3 * i, 3 * i) = e.covariance;
    out.joint_covariance(3 * n + i, 3 * n + i) = e.range_offset_variance;
  }
}

}  // namespace uwb::calibration
