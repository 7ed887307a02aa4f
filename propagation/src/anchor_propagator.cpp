#include "uwb/propagation/anchor_propagator.hpp"

#include "uwb/propagation/heading_fit.hpp"
#include "uwb/propagation/planar_gauge.hpp"
#include "uwb/propagation/rotation_moments.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

namespace uwb::propagation {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool symmetric_psd(const Eigen::Matrix2d& m) {
  if (!m.allFinite()) return false;
  if (std::abs(m(0, 1) - m(1, 0)) > 1e-9 * (1.0 + m.cwiseAbs().maxCoeff())) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(m);
  return eig.eigenvalues().minCoeff() >= -1e-12;
}

double largest_sigma(const Eigen::Matrix2d& m) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (m + m.transpose()));
  return std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
}

}  // namespace

std::string validate(const PropagatorOptions& o) {
  if (!std::isfinite(o.scale_sigma) || o.scale_sigma < 0.0) return "scale_sigma must be finite and >= 0";
  if (!std::isfinite(o.heading_drift_sigma_rad) || o.heading_drift_sigma_rad < 0.0)
    return "heading_drift_sigma_rad must be finite and >= 0";
  if (!(o.trigger_sigma_m > 0.0)) return "trigger_sigma_m must be > 0";
  return {};
}

AnchorPropagator::AnchorPropagator(PropagatorOptions options)
    : options_(options), heading_sigma_(kInf) {
  const std::string why = validate(options_);
  if (!why.empty()) throw std::invalid_argument("propagator options: " + why);
}

double AnchorPropagator::heading_variance() const {
  return heading_known_ ? heading_sigma_ * heading_sigma_ : kInf;
}

std::string AnchorPropagator::on_calibration(const std::vector<AnchorState>& map) {
  if (map.size() < 3) return "a map needs at least 3 anchors";
  std::set<std::uint16_t> ids;
  std::vector<Eigen::Vector3d> positions;
  for (const auto& a : map) {
    if (!ids.insert(a.id).second) return "duplicate anchor id " + std::to_string(a.id);
    if (!a.position.allFinite() || !a.covariance.allFinite())
      return "anchor " + std::to_string(a.id) + ": non-finite position or covariance";
    if (!symmetric_psd(a.covariance.topLeftCorner<2, 2>()))
      return "anchor " + std::to_string(a.id) + ": covariance not symmetric positive semi-definite";
    positions.push_back(a.position);
  }
  if (!planar_gauge(positions)) return "degenerate map: anchors 0, 1, 2 collinear or coincident";

  bool same_anchors = map_.size() == map.size();
  for (std::size_t i = 0; same_anchors && i < map.size(); ++i) same_anchors = map_[i].id == map[i].id;

  bool known = false;
  double heading = 0.0, sigma = kInf;
  if (same_anchors) {
    const std::size_t n = map.size();
    std::vector<Eigen::Vector2d> prev(n), cur(n);
    std::vector<double> eq_sigma(n);
    const double s2 = options_.scale_sigma * options_.scale_sigma;
    for (std::size_t i = 0; i < n; ++i) {
      prev[i] = map_[i].position.head<2>();
      cur[i] = map[i].position.head<2>();
      const double var = 0.5 * (map_[i].covariance.topLeftCorner<2, 2>().trace() +
                                map[i].covariance.topLeftCorner<2, 2>().trace() +
                                odometry_covariance_[i].trace()) +
                         s2 * displacement_[i].squaredNorm();
      eq_sigma[i] = std::sqrt(std::max(var, 1e-8));
    }
    const HeadingFit fit = fit_heading(prev, cur, displacement_, eq_sigma);
    // The prior: last heading carried into the new map frame, widened by the drift.
    double rotation = 0.0;
    bool have_rotation = false;
    if (fit.ok) {
      rotation = fit.frame_rotation_rad;
      have_rotation = true;
    } else if (const HeadingFit r = fit_frame_rotation(prev, cur); r.ok) {
      rotation = r.frame_rotation_rad;
      have_rotation = true;
    }
    const bool prior = heading_known_ && have_rotation;
    const double prior_mean = wrap_angle(heading_ + rotation);
    const double prior_var = heading_sigma_ * heading_sigma_ +
                             options_.heading_drift_sigma_rad * options_.heading_drift_sigma_rad;
    // A fit wider than a radian says little: the Gaussian-angle model would not hold.
    const bool measured = fit.ok && fit.heading_sigma_rad < 1.0;
    if (measured && prior) {
      const double mvar = fit.heading_sigma_rad * fit.heading_sigma_rad;
      const double gain = prior_var / (prior_var + mvar);
      heading = wrap_angle(prior_mean + gain * wrap_angle(fit.heading_rad - prior_mean));
      sigma = std::sqrt((1.0 - gain) * prior_var);
      known = true;
    } else if (measured) {
      heading = fit.heading_rad;
      sigma = fit.heading_sigma_rad;
      known = true;
    } else if (prior) {
      heading = prior_mean;
      sigma = std::sqrt(prior_var);
      known = sigma < 1.0;
    }
  }
  map_ = map;
  displacement_.assign(map.size(), Eigen::Vector2d::Zero());
  odometry_covariance_.assign(map.size(), Eigen::Matrix2d::Zero());
  heading_known_ = known;
  heading_ = known ? heading : 0.0;
  heading_sigma_ = known ? sigma : kInf;
  dirty_ = true;
  return {};
}

std::string AnchorPropagator::on_odometry(const OdometryIncrement& inc) {
  if (map_.empty()) return "no calibrated map yet";
  std::size_t index = map_.size();
  for (std::size_t i = 0; i < map_.size(); ++i)
    if (map_[i].id == inc.anchor_id) index = i;
  if (index == map_.size()) return "unknown anchor id " + std::to_string(inc.anchor_id);
  if (!inc.displacement.allFinite()) return "non-finite displacement";
  if (!symmetric_psd(inc.covariance)) return "odometry covariance not symmetric positive semi-definite";
  displacement_[index] += inc.displacement;
  odometry_covariance_[index] += inc.covariance;
  dirty_ = true;
  return {};
}

void AnchorPropagator::refresh() const {
  if (!dirty_) return;
  dirty_ = false;
  propagated_.clear();
  max_sigma_ = kInf;
  if (map_.empty()) return;
  const std::size_t n = map_.size();
  const auto en = static_cast<Eigen::Index>(n);
  const double var = heading_variance();
  const Eigen::Matrix2d mean_rotation = expected_rotation(heading_, var);
  const double s2 = options_.scale_sigma * options_.scale_sigma;

  std::vector<Eigen::Vector3d> q(n);
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(2 * en, 2 * en);
  for (std::size_t i = 0; i < n; ++i) {
    q[i] = map_[i].position;
    q[i].head<2>() += mean_rotation * displacement_[i];
    const auto bi = 2 * static_cast<Eigen::Index>(i);
    cov.block<2, 2>(bi, bi) += map_[i].covariance.topLeftCorner<2, 2>() +
                               expected_rotated(odometry_covariance_[i], heading_, var) +
                               s2 * expected_rotated(displacement_[i] * displacement_[i].transpose(), heading_, var);
    for (std::size_t j = 0; j < n; ++j) {
      const auto bj = 2 * static_cast<Eigen::Index>(j);
      const Eigen::Matrix2d m = displacement_[i] * displacement_[j].transpose();
      cov.block<2, 2>(bi, bj) += expected_rotated(m, heading_, var) - mean_rotation * m * mean_rotation.transpose();
    }
  }
  std::vector<Eigen::Vector3d> gauge_positions;
  Eigen::MatrixXd gauge_cov;
  if (!to_planar_gauge(q, cov, gauge_positions, gauge_cov)) {
    gauge_positions = q;  // degenerate propagated geometry: stay in the last calibration's frame
    gauge_cov = cov;
  }
  propagated_.resize(n);
  max_sigma_ = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto bi = 2 * static_cast<Eigen::Index>(i);
    AnchorState& a = propagated_[i];
    a.id = map_[i].id;
    a.position = gauge_positions[i];
    a.covariance = map_[i].covariance;
    const Eigen::Matrix2d block = 0.5 * (gauge_cov.block<2, 2>(bi, bi) + gauge_cov.block<2, 2>(bi, bi).transpose());
    a.covariance.topLeftCorner<2, 2>() = block;
    a.covariance.block<2, 1>(0, 2).setZero();
    a.covariance.block<1, 2>(2, 0).setZero();
    max_sigma_ = std::max(max_sigma_, largest_sigma(block));
  }
}

std::vector<AnchorState> AnchorPropagator::propagated() const {
  refresh();
  return propagated_;
}

double AnchorPropagator::max_sigma_m() const {
  refresh();
  return max_sigma_;
}

bool AnchorPropagator::recalibration_due() const { return max_sigma_m() > options_.trigger_sigma_m; }

}  // namespace uwb::propagation
