#include "uwb/calibration/crlb.hpp"

#include "frame_model.hpp"
#include "uwb/calibration/map_frame.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace uwb::calibration {

CrlbResult crlb(const std::vector<AnchorSpec>& anchors, const std::vector<Eigen::Vector3d>& true_positions,
                const std::vector<RangeSigma>& ranges, int dimensions, bool with_bias) {
  CrlbResult out;
  std::vector<Eigen::Vector3d> p;
  try {
    p = to_map_frame(anchors, true_positions, dimensions);
  } catch (const std::invalid_argument& e) {
    out.reason = e.what();
    return out;
  }
  detail::FrameModel frame;
  if (!detail::build_frame(anchors, dimensions, frame, out.reason)) return out;
  std::unordered_map<std::uint16_t, int> index;
  for (std::size_t i = 0; i < anchors.size(); ++i) index[anchors[i].id] = static_cast<int>(i);
  const int nf = frame.nfree;
  const int np = nf + (with_bias ? 1 : 0);
  Eigen::MatrixXd fim = Eigen::MatrixXd::Zero(np, np);
  Eigen::VectorXd row(np);
  for (const auto& r : ranges) {
    const auto a = index.find(r.from), b = index.find(r.to);
    if (a == index.end() || b == index.end() || a->second == b->second) {
      out.reason = "crlb: range " + std::to_string(r.from) + "->" + std::to_string(r.to) + " names an unknown anchor";
      return out;
    }
    if (!(r.sigma_m > 0.0) || !std::isfinite(r.sigma_m)) {
      out.reason = "crlb: range " + std::to_string(r.from) + "->" + std::to_string(r.to) + " has no positive sigma";
      return out;
    }
    Eigen::Vector3d u = p[static_cast<std::size_t>(a->second)] - p[static_cast<std::size_t>(b->second)];
    if (u.norm() < 1e-12) {
      out.reason = "crlb: anchors " + std::to_string(r.from) + " and " + std::to_string(r.to) + " coincide";
      return out;
    }
    u.normalize();
    row.setZero();
    const auto& pa = frame.params[static_cast<std::size_t>(a->second)];
    const auto& pb = frame.params[static_cast<std::size_t>(b->second)];
    for (int k = 0; k < pa.nfree; ++k) row(pa.offset + k) += u.dot(pa.basis.col(k));
    for (int k = 0; k < pb.nfree; ++k) row(pb.offset + k) -= u.dot(pb.basis.col(k));
    if (with_bias) row(nf) = 1.0;
    fim += row * row.transpose() / (r.sigma_m * r.sigma_m);
  }
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(np, np);
  if (np > 0) {
    Eigen::LDLT<Eigen::MatrixXd> ldlt(fim);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(fim, Eigen::EigenvaluesOnly);
    if (ldlt.info() != Eigen::Success || es.eigenvalues()(0) <= 1e-12 * std::max(es.eigenvalues().maxCoeff(), 1e-300)) {
      out.reason = "crlb: the Fisher information is singular (the ranges do not determine the positions)";
      return out;
    }
    cov = ldlt.solve(Eigen::MatrixXd::Identity(np, np));
  }
  out.covariance.resize(anchors.size());
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    const auto& a = frame.params[i];
    out.covariance[i].setZero();
    if (a.nfree) {
      const Eigen::MatrixXd b = a.basis.leftCols(a.nfree);
      out.covariance[i] = b * cov.block(a.offset, a.offset, a.nfree, a.nfree) * b.transpose();
    }
    out.trace_m2 += out.covariance[i].trace();
  }
  out.rms_per_anchor_m = std::sqrt(out.trace_m2 / static_cast<double>(anchors.size()));
  if (with_bias) out.bias_variance_m2 = cov(nf, nf);
  out.ok = true;
  return out;
}

}  // namespace uwb::calibration
