#include "map_belief.hpp"

#include <algorithm>
#include <cmath>

namespace uwb::calibration::detail {
namespace {

constexpr double kHeldVariance = 1e-10;  // m^2: below this a coordinate is held, not estimated

bool contains(const std::vector<std::uint16_t>& ids, std::uint16_t id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

ThetaLayout layout_of(const std::vector<AnchorEstimate>& anchors, const std::vector<std::uint16_t>& moving, int dims) {
  ThetaLayout l;
  l.position.assign(anchors.size(), {-1, -1, -1});
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    const AnchorEstimate& a = anchors[i];
    if (a.is_fixed || contains(moving, a.id)) continue;
    for (int k = 0; k < dims; ++k)
      if (a.covariance(k, k) > kHeldVariance) l.position[i][static_cast<std::size_t>(k)] = l.positions++;
  }
  return l;
}

// Offsets the map did not estimate: each about a common value, both unknown (see RefinerOptions).
void unknown_offset_prior(MapBelief& b, const RefinerOptions& o) {
  const double s2 = o.unknown_offset_sigma_m * o.unknown_offset_sigma_m;
  const double c2 = o.common_offset_sigma_m * o.common_offset_sigma_m;
  for (std::size_t i = 0; i < b.anchors.size(); ++i) {
    if (b.offset_known[i]) continue;
    for (std::size_t j = 0; j < b.anchors.size(); ++j)
      if (!b.offset_known[j]) b.cov(b.layout.offset(i), b.layout.offset(j)) = c2 + (i == j ? s2 : 0.0);
  }
}

// From the map's joint covariance when it has one (the offsets it did not estimate get the
// unknown prior instead), else from each anchor's own blocks.
void fill_covariance(MapBelief& b, const Eigen::MatrixXd* joint) {
  const ThetaLayout& l = b.layout;
  const auto n = static_cast<Eigen::Index>(b.anchors.size());
  b.cov = Eigen::MatrixXd::Zero(b.size(), b.size());
  if (joint && joint->rows() == 4 * n && joint->cols() == 4 * n) {
    const auto pairs = l.joint_pairs(b.offset_known);
    for (const auto& [ti, ji] : pairs)
      for (const auto& [tj, jj] : pairs) b.cov(ti, tj) = (*joint)(ji, jj);
    return;
  }
  for (std::size_t i = 0; i < b.anchors.size(); ++i) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        if (l.at(i, r) >= 0 && l.at(i, c) >= 0) b.cov(l.at(i, r), l.at(i, c)) = b.anchors[i].covariance(r, c);
    if (b.offset_known[i]) b.cov(l.offset(i), l.offset(i)) = b.anchors[i].range_offset_variance;
  }
}

}  // namespace

int MapBelief::anchor_of(std::uint16_t id) const {
  for (std::size_t i = 0; i < anchors.size(); ++i)
    if (anchors[i].id == id) return static_cast<int>(i);
  return -1;
}

std::vector<std::pair<int, int>> ThetaLayout::joint_pairs(const std::vector<bool>& with_offset) const {
  std::vector<std::pair<int, int>> pairs;
  const int n = static_cast<int>(anchors());
  for (std::size_t i = 0; i < anchors(); ++i)
    for (int k = 0; k < 3; ++k)
      if (at(i, k) >= 0) pairs.emplace_back(at(i, k), 3 * static_cast<int>(i) + k);
  for (std::size_t i = 0; i < anchors(); ++i)
    if (with_offset.empty() || with_offset[i]) pairs.emplace_back(offset(i), 3 * n + static_cast<int>(i));
  return pairs;
}

Eigen::VectorXd MapBelief::mean() const {
  return layout.pack([&](std::size_t i, int k) { return anchors[i].position(k); },
                     [&](std::size_t i) { return offset(static_cast<Eigen::Index>(i)); });
}

void MapBelief::set_mean(const Eigen::VectorXd& theta) {
  layout.unpack(
      theta, [&](std::size_t i, int k, double v) { anchors[i].position(k) = v; },
      [&](std::size_t i, double v) { offset(static_cast<Eigen::Index>(i)) = v; });
}

MapBelief make_belief(const std::vector<AnchorEstimate>& map, double stamp_s, const Eigen::MatrixXd* joint,
                      const std::vector<std::uint16_t>& moving, const RefinerOptions& options) {
  MapBelief b;
  b.anchors = map;
  b.stamp_s = stamp_s;
  b.layout = layout_of(map, moving, options.dimensions);
  b.offset.resize(static_cast<Eigen::Index>(map.size()));
  b.offset_known.resize(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    b.offset(static_cast<Eigen::Index>(i)) = map[i].range_offset;
    b.offset_known[i] = map[i].range_offset_variance > 0.0;
  }
  fill_covariance(b, joint);
  unknown_offset_prior(b, options);
  return b;
}

void diffuse(MapBelief& b, double stamp_s, const RefinerOptions& o) {
  if (!std::isfinite(b.stamp_s)) b.stamp_s = stamp_s;  // reset without a stamp: from the first one
  const double dt = stamp_s - b.stamp_s;
  if (!(dt > 0.0)) return;
  b.stamp_s = stamp_s;
  const double qp = o.position_walk_m_per_sqrt_s * o.position_walk_m_per_sqrt_s * dt;
  const double qo = o.offset_walk_m_per_sqrt_s * o.offset_walk_m_per_sqrt_s * dt;
  for (int k = 0; k < b.layout.positions; ++k) b.cov(k, k) += qp;
  for (std::size_t i = 0; i < b.anchors.size(); ++i) b.cov(b.layout.offset(i), b.layout.offset(i)) += qo;
}

namespace {

// The offsets' covariance about their mean, M P M with M = I - 1 1^T / n: what a tag sees (its
// own offset takes up their common value).
Eigen::MatrixXd deviation_covariance(const MapBelief& b) {
  const auto n = static_cast<Eigen::Index>(b.anchors.size());
  const Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / static_cast<double>(n));
  return m * b.cov.bottomRightCorner(n, n) * m;
}

}  // namespace

std::vector<CarriedOffset> offsets_of(const MapBelief& b) {
  std::vector<CarriedOffset> out;
  for (std::size_t i = 0; i < b.anchors.size(); ++i)
    out.push_back({b.anchors[i].id, b.offset(static_cast<Eigen::Index>(i)),
                   std::max(b.cov(b.layout.offset(i), b.layout.offset(i)), 1e-12)});
  return out;
}

std::vector<AnchorEstimate> to_map(const MapBelief& b) {
  std::vector<AnchorEstimate> out = b.anchors;
  const Eigen::MatrixXd dev = deviation_covariance(b);
  const ThetaLayout& l = b.layout;
  for (std::size_t i = 0; i < out.size(); ++i) {
    AnchorEstimate& a = out[i];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        // Held coordinates keep what the map said of them (a moving anchor's, the gauge's zeros).
        if (l.at(i, r) >= 0 && l.at(i, c) >= 0) a.covariance(r, c) = b.cov(l.at(i, r), l.at(i, c));
        else if (l.at(i, r) >= 0 || l.at(i, c) >= 0) a.covariance(r, c) = 0.0;
      }
    const auto k = static_cast<Eigen::Index>(i);
    a.range_offset = b.offset(k);
    a.range_offset_variance = std::max(dev(k, k), 1e-12);
  }
  return out;
}

Eigen::MatrixXd joint_covariance(const MapBelief& b) {
  const auto n = static_cast<Eigen::Index>(b.anchors.size());
  Eigen::MatrixXd joint = Eigen::MatrixXd::Zero(4 * n, 4 * n);
  const auto pairs = b.layout.joint_pairs();
  for (const auto& [ti, ji] : pairs)
    for (const auto& [tj, jj] : pairs) joint(ji, jj) = b.cov(ti, tj);
  return joint;
}

}  // namespace uwb::calibration::detail
