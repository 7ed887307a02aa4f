#include "uwb/localization/anchor_offset_learner.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace uwb::localization {

const char* validate_anchor_offset_options(const AnchorOffsetOptions& o) noexcept {
  if (!(std::isfinite(o.prior_sigma_m) && o.prior_sigma_m > 0.0)) {
    return "prior_sigma_m must be finite and > 0";
  }
  if (!(std::isfinite(o.systematic_sigma_m) && o.systematic_sigma_m >= 0.0)) {
    return "systematic_sigma_m must be finite and >= 0";
  }
  if (!(std::isfinite(o.segment_length_m) && o.segment_length_m > 0.0)) {
    return "segment_length_m must be finite and > 0";
  }
  if (!(std::isfinite(o.process_sigma_m_per_sqrt_s) && o.process_sigma_m_per_sqrt_s >= 0.0)) {
    return "process_sigma_m_per_sqrt_s must be finite and >= 0";
  }
  if (!(std::isfinite(o.refresh_period_s) && o.refresh_period_s >= 0.0)) {
    return "refresh_period_s must be finite and >= 0";
  }
  return nullptr;
}

namespace {

// What one fix says about the offsets of the anchors it ranged to (indices into the fix).
struct FixInformation {
  Eigen::MatrixXd information;  // Lambda_t, n x n
  Eigen::VectorXd vector;       // eta_t
  double systematic_share = 0.0;
};

// The fix linearised at its solution: range i's residual with the learnt offsets put back,
//   y_i = d_i - o_i - b_hat - |p_hat - a_i|    (o_i the map's offset only),
// is y = J x + delta + e with x = (position, b) and J's rows (u_i^T, 1). The residual of a range
// is correlated with the fix: the fix moves (and b shifts) to absorb part of any offset, so a
// range's residual shows only (1 - h_ii) of its anchor's offset and spreads the rest over the
// others (h = the hat matrix). Solving jointly for x and delta and marginalising x gives delta
// the information Lambda_t = W - W J A^-1 J^T W = W (I - H), A = J^T W J + (z's height prior),
// and the information vector eta_t = Lambda_t y: its diagonal w_i (1 - h_ii) is the leverage
// correction, its off-diagonals put back what the fix moved onto the other ranges. b is free
// here (not the tag tracker's prior, which learnt from the same ranges): Lambda_t 1 = 0, so
// the anchors' common offset is left to the tags, as the gauge says. A tag at one place thus
// learns nothing about offset patterns that mimic a move of the tag; other places and other
// tags fill those in.
bool fix_information(const AnchorRange* ranges, int n, const Fix& fix, const Options& o,
                     const AnchorOffsetOptions& learner, const std::vector<double>& map_offset,
                     FixInformation& out) {
  const int d = o.dimensions;
  Eigen::MatrixXd j(n, d + 1);
  Eigen::VectorXd w(n), y(n);
  const double default_variance = o.default_range_stddev_m * o.default_range_stddev_m;
  const double systematic = learner.systematic_sigma_m * learner.systematic_sigma_m;
  out.systematic_share = 0.0;
  for (int i = 0; i < n; ++i) {
    const AnchorRange& r = ranges[i];
    const Eigen::Vector3d delta = fix.position - r.anchor_position;
    const double distance = delta.norm();
    if (!(distance > 1e-6)) return false;
    const Eigen::Vector3d u = delta / distance;
    j.row(i).head(d) = u.head(d).transpose();
    j(i, d) = 1.0;
    // The variance without the offsets' own uncertainty (that is what is being estimated):
    // white sample noise, plus what one place shares over time (pair error, anchor position).
    const double sample = r.stddev_m > 0.0 ? r.stddev_m * r.stddev_m : default_variance;
    const double shared = systematic + u.dot(r.anchor_covariance * u);
    w[i] = 1.0 / std::max(sample + shared, 1e-12);
    out.systematic_share += shared * w[i] / n;
    y[i] = r.distance_m - map_offset[static_cast<std::size_t>(i)] - fix.offset_m - distance;
  }
  Eigen::MatrixXd a = j.transpose() * w.asDiagonal() * j;
  if (d == 3 && o.height_prior_sigma_m > 0.0) a(2, 2) += 1.0 / (o.height_prior_sigma_m * o.height_prior_sigma_m);
  const Eigen::LDLT<Eigen::MatrixXd> solver(a);
  if (solver.info() != Eigen::Success || !(solver.vectorD().array() > 0.0).all()) return false;
  const Eigen::MatrixXd wj = w.asDiagonal() * j;
  out.information = Eigen::MatrixXd(w.asDiagonal()) - wj * solver.solve(wj.transpose());
  out.vector = out.information * y;
  return out.information.allFinite() && out.vector.allFinite();
}

}  // namespace

AnchorOffsetLearner::AnchorOffsetLearner(const AnchorOffsetOptions& options) : options_(options) {}

bool AnchorOffsetLearner::set_map(const std::vector<MapAnchor>& anchors) {
  bool same = anchors.size() == map_.size();
  for (std::size_t k = 0; same && k < anchors.size(); ++k) {
    const auto it = slot_.find(anchors[k].id);
    same = it != slot_.end() &&
           map_[it->second].range_offset_m == anchors[k].range_offset_m &&
           map_[it->second].range_offset_variance_m2 == anchors[k].range_offset_variance_m2;
  }
  if (same) return false;
  if (rebase(anchors)) return false;
  const bool had_learnt = fixes_learnt_ > 0;
  map_ = anchors;
  reset();
  return had_learnt;
}

// The same anchors with other offsets (a refined map): what the fixes said is about the ranges'
// whole offsets o_i + delta_i, so it holds for the new map's o'_i too once re-expressed, delta' =
// delta + o_i - o'_i. In information form a segment's (Lambda, eta) over delta becomes (Lambda,
// eta - Lambda (o' - o)). The old map's prior N(0, V) on delta is taken out of the closed state and
// the new map's N(0, V') put in: the new map's estimate is the prior the fixes now correct.
bool AnchorOffsetLearner::rebase(const std::vector<MapAnchor>& anchors) {
  if (anchors.size() != map_.size() || fixes_learnt_ == 0) return false;
  const int n = static_cast<int>(map_.size());
  Eigen::VectorXd shift(n), old_prior(n), new_prior(n);
  for (const MapAnchor& a : anchors) {
    const auto it = slot_.find(a.id);
    if (it == slot_.end()) return false;
    const MapAnchor& before = map_[static_cast<std::size_t>(it->second)];
    shift[it->second] = a.range_offset_m - before.range_offset_m;
    old_prior[it->second] = prior_information(before);
    new_prior[it->second] = prior_information(a);
  }
  // The closed state less the old prior is what the closed segments said. The random walk has
  // loosened the state since the prior went in, which can leave directions with less than the
  // prior: those carry no data (eigenvalues clamped at 0).
  Eigen::MatrixXd data = closed_information_;
  data.diagonal() -= old_prior;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (data + data.transpose()));
  if (eig.info() != Eigen::Success) return false;
  const Eigen::VectorXd kept = eig.eigenvalues().cwiseMax(0.0);
  data = eig.eigenvectors() * kept.asDiagonal() * eig.eigenvectors().transpose();
  closed_vector_ -= data * shift;  // the prior's mean is 0: eta is the data's alone
  closed_information_ = data;
  closed_information_.diagonal() += new_prior;
  open_information_.setZero();
  open_vector_.setZero();
  for (auto& [tag, segment] : open_) {
    for (std::size_t a = 0; a < segment.slots.size(); ++a)
      for (std::size_t b = 0; b < segment.slots.size(); ++b)
        segment.vector[static_cast<Eigen::Index>(a)] -=
            segment.information(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) * shift[segment.slots[b]];
    add_scaled(segment, +1.0, open_information_, open_vector_);
  }
  std::vector<MapAnchor> ordered(map_.size());
  for (const MapAnchor& a : anchors) ordered[static_cast<std::size_t>(slot_.at(a.id))] = a;
  map_ = std::move(ordered);
  dirty_ = true;
  refreshed_ = false;  // the estimate held was about the old offsets: solve again at the next apply()
  return true;
}

double AnchorOffsetLearner::prior_information(const MapAnchor& a) const {
  const double v = a.range_offset_variance_m2;
  return 1.0 / (v > 0.0 ? v : options_.prior_sigma_m * options_.prior_sigma_m);
}

void AnchorOffsetLearner::reset() {
  const int n = static_cast<int>(map_.size());
  slot_.clear();
  for (int k = 0; k < n; ++k) slot_[map_[k].id] = k;
  // The prior: the map's own estimate of each offset when it made one (the learnt correction of
  // it is then N(0, its variance): the calibrator's estimate wins where it is the better one),
  // else the spread of device offsets about their common value.
  closed_information_ = Eigen::MatrixXd::Zero(n, n);
  closed_vector_ = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; ++k) closed_information_(k, k) = prior_information(map_[static_cast<std::size_t>(k)]);
  closed_stamp_set_ = false;
  open_.clear();
  open_information_ = Eigen::MatrixXd::Zero(n, n);
  open_vector_ = Eigen::VectorXd::Zero(n);
  seen_.assign(static_cast<std::size_t>(n), false);
  dirty_ = true;
  refreshed_ = false;
  fixes_learnt_ = 0;
}

// Random walk of the offsets since the closed state's stamp: Sigma += q^2 dt I (through the
// covariance: the information form has no cheaper way; refresh() calls it, at most once a period).
void AnchorOffsetLearner::grow_closed(double stamp_s) {
  if (!std::isfinite(stamp_s)) return;
  const double q = options_.process_sigma_m_per_sqrt_s;
  if (closed_stamp_set_ && stamp_s > closed_stamp_s_ && q > 0.0) {
    const int n = static_cast<int>(map_.size());
    const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
    const Eigen::LDLT<Eigen::MatrixXd> closed(closed_information_);
    const Eigen::VectorXd mean = closed.solve(closed_vector_);
    Eigen::MatrixXd covariance = closed.solve(identity);
    covariance.diagonal().array() += q * q * (stamp_s - closed_stamp_s_);
    closed_information_ = Eigen::LDLT<Eigen::MatrixXd>(covariance).solve(identity);
    closed_vector_ = closed_information_ * mean;
  }
  if (!closed_stamp_set_ || stamp_s > closed_stamp_s_) closed_stamp_s_ = stamp_s;
  closed_stamp_set_ = true;
}

// The segment's local index of a state slot, added (zero information) if new.
int AnchorOffsetLearner::local_index(Segment& segment, int slot) {
  const auto it = std::find(segment.slots.begin(), segment.slots.end(), slot);
  if (it != segment.slots.end()) return static_cast<int>(it - segment.slots.begin());
  const int k = static_cast<int>(segment.slots.size());
  segment.slots.push_back(slot);
  segment.information.conservativeResize(k + 1, k + 1);
  segment.information.row(k).setZero();
  segment.information.col(k).setZero();
  segment.vector.conservativeResize(k + 1);
  segment.vector[k] = 0.0;
  return k;
}

// Adds sign x a segment's information to (info, vec). Its n fixes share the pairs' systematic
// errors, which make up the share rho of each range's variance. The segment's mean residual has
// variance (rho + (1-rho)/n) times one fix's, so its information is the fixes' mean information
// over that factor: it grows like n while the white noise dominates and saturates at 1/rho
// fixes' worth (a tag standing still does not learn an anchor's offset better than its own pair
// error allows).
void AnchorOffsetLearner::add_scaled(const Segment& s, double sign, Eigen::MatrixXd& info,
                                     Eigen::VectorXd& vec) const {
  if (s.fixes == 0) return;
  const double n = s.fixes;
  const double rho = s.systematic_share / n;
  const double scale = sign / (n * (rho + (1.0 - rho) / n));
  const int k = static_cast<int>(s.slots.size());
  for (int a = 0; a < k; ++a) {
    vec[s.slots[a]] += scale * s.vector[a];
    for (int b = 0; b < k; ++b) info(s.slots[a], s.slots[b]) += scale * s.information(a, b);
  }
}

// Folds a finished segment into the closed state (a Kalman update, in information form an addition).
void AnchorOffsetLearner::close_segment(Segment& segment) {
  add_scaled(segment, -1.0, open_information_, open_vector_);
  add_scaled(segment, +1.0, closed_information_, closed_vector_);
  segment = Segment{};
}

// The estimate now: the closed state, grown to stamp_s, fused with every open segment; then the
// gauge: C = I - 11^T / N keeps the deviations from the anchors' mean (mean C m, covariance
// C Sigma C), the part every tag's own offset cannot absorb.
void AnchorOffsetLearner::refresh(double stamp_s) {
  const int n = static_cast<int>(map_.size());
  grow_closed(stamp_s);
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::LDLT<Eigen::MatrixXd> posterior(closed_information_ + open_information_);
  const Eigen::MatrixXd sigma = posterior.solve(identity);
  const Eigen::VectorXd mean = posterior.solve(closed_vector_ + open_vector_);
  const Eigen::MatrixXd centre = identity - Eigen::MatrixXd::Constant(n, n, 1.0 / n);
  mean_ = centre * mean;
  variance_ = (centre * sigma * centre).diagonal();
  dirty_ = false;
  refreshed_ = true;
  refreshed_s_ = stamp_s;
}

void AnchorOffsetLearner::apply(AnchorRange* ranges, std::size_t count, double stamp_s) {
  if (fixes_learnt_ == 0 || ranges == nullptr) return;
  const bool due = !refreshed_ || !(stamp_s >= refreshed_s_) ||
                   stamp_s - refreshed_s_ >= options_.refresh_period_s;
  if (dirty_ && due) refresh(stamp_s);
  for (std::size_t k = 0; k < count; ++k) {
    const auto it = slot_.find(ranges[k].anchor_id);
    if (it == slot_.end() || !seen_[static_cast<std::size_t>(it->second)]) continue;
    ranges[k].range_offset_m += mean_[it->second];
    // The map's variance was the learner's prior: the posterior already holds it.
    ranges[k].range_offset_variance_m2 = variance_[it->second];
  }
}

std::optional<AnchorOffsetLearner::Estimate> AnchorOffsetLearner::estimate(std::uint16_t anchor,
                                                                         double stamp_s) {
  const auto it = slot_.find(anchor);
  if (fixes_learnt_ == 0 || it == slot_.end()) return std::nullopt;
  if (dirty_) refresh(stamp_s);
  return Estimate{mean_[it->second], variance_[it->second]};
}

bool AnchorOffsetLearner::learn(std::uint16_t tag, double stamp_s, const AnchorRange* ranges,
                                std::size_t count, const Fix& fix, const Options& o) {
  const int n = static_cast<int>(count);
  // Only fixes whose every range is believed: redundant (>= 2 ranges beyond the unknowns, so
  // the residuals carry something), consistent, one solution, nothing left out.
  if (ranges == nullptr || !fix.ok || fix.ambiguous || !fix.consistent || fix.rejected_count > 0 ||
      fix.ranges_dropped > 0 || fix.anchors_used != n || n < o.dimensions + 2 ||
      (o.dimensions != 2 && o.dimensions != 3)) {
    return false;
  }
  std::vector<int> slots(count);
  std::vector<double> map_offset(count);
  for (int i = 0; i < n; ++i) {
    const auto it = slot_.find(ranges[i].anchor_id);
    if (it == slot_.end()) return false;
    slots[static_cast<std::size_t>(i)] = it->second;
    map_offset[static_cast<std::size_t>(i)] = map_[static_cast<std::size_t>(it->second)].range_offset_m;
  }
  FixInformation f;
  if (!fix_information(ranges, n, fix, o, options_, map_offset, f)) return false;
  // The tag's segment: a new one (the old one closed into the state) once it moved far enough
  // for its pair errors to be new ones. Its share of the open sum is taken out, grown, put back.
  Segment& segment = open_[tag];
  if (segment.fixes > 0 && (fix.position - segment.start).norm() > options_.segment_length_m) {
    close_segment(segment);
  }
  if (segment.fixes == 0) {
    segment.start = fix.position;
    if (!closed_stamp_set_) grow_closed(stamp_s);
  }
  add_scaled(segment, -1.0, open_information_, open_vector_);
  std::vector<int> local(count);
  for (int i = 0; i < n; ++i) {
    const int si = slots[static_cast<std::size_t>(i)];
    seen_[static_cast<std::size_t>(si)] = true;
    local[static_cast<std::size_t>(i)] = local_index(segment, si);
  }
  for (int i = 0; i < n; ++i) {
    const int li = local[static_cast<std::size_t>(i)];
    segment.vector[li] += f.vector[i];
    for (int k = 0; k < n; ++k) segment.information(li, local[static_cast<std::size_t>(k)]) += f.information(i, k);
  }
  ++segment.fixes;
  segment.systematic_share += f.systematic_share;
  add_scaled(segment, +1.0, open_information_, open_vector_);
  ++fixes_learnt_;
  dirty_ = true;
  return true;
}

}  // namespace uwb::localization
