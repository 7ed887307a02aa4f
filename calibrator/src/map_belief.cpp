#include "map_belief.hpp"

#include <algorithm>
#include <cmath>

namespace uwb::calibration::detail {
namespace {

constexpr double kHeldVariance = 1e-10;  // m^2: below this a coordinate is held, not estimated

bool contains(const std::vector<std::uint16_t>& ids, std::uint16_t id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

void index_coordinates(MapBelief& b, const std::vector<std::uint16_t>& moving, int dims) {
  b.index.assign(b.anchors.size(), {-1, -1, -1});
  b.npos = 0;
  for (std::size_t i = 0; i < b.anchors.size(); ++i) {
    const AnchorEstimate& a = b.anchors[i];
    if (a.is_fixed || contains(moving, a.id)) continue;
    for (int k = 0; k < dims; ++k)
      if (a.covariance(k, k) > kHeldVariance) b.index[i][static_cast<std::size_t>(k)] = b.npos++;
  }
}

// Offsets the map did not estimate: each about a common value, both unknown (see RefinerOptions).
void unknown_offset_prior(MapBelief& b, const RefinerOptions& o) {
  const double s2 = o.unknown_offset_sigma_m * o.unknown_offset_sigma_m;
  const double c2 = o.common_offset_sigma_m * o.common_offset_sigma_m;
  for (std::size_t i = 0; i < b.anchors.size(); ++i) {
    if (b.offset_known[i]) continue;
    for (std::size_t j = 0; j < b.anchors.size(); ++j)
      if (!b.offset_known[j]) b.cov(b.offset_index(i), b.offset_index(j)) = c2 + (i == j ? s2 : 0.0);
  }
}

// theta's entry for a position coordinate or offset in the joint layout [3 per anchor, offsets].
std::vector<std::pair<int, int>> joint_rows(const MapBelief& b) {
  std::vector<std::pair<int, int>> rows;  // (theta index, joint index)
  const int n = static_cast<int>(b.anchors.size());
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      if (b.index[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] >= 0)
        rows.emplace_back(b.index[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)], 3 * i + k);
  for (int i = 0; i < n; ++i)
    if (b.offset_known[static_cast<std::size_t>(i)]) rows.emplace_back(b.offset_index(static_cast<std::size_t>(i)), 3 * n + i);
  return rows;
}

void fill_covariance(MapBelief& b, const Eigen::MatrixXd* joint) {
  const int n = static_cast<int>(b.anchors.size());
  b.cov = Eigen::MatrixXd::Zero(b.size(), b.size());
  if (joint && joint->rows() == 4 * n && joint->cols() == 4 * n) {
    const auto rows = joint_rows(b);
    for (const auto& [ti, ji] : rows)
      for (const auto& [tj, jj] : rows) b.cov(ti, tj) = (*joint)(ji, jj);
    return;
  }
  for (std::size_t i = 0; i < b.anchors.size(); ++i) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        if (b.index[i][static_cast<std::size_t>(r)] >= 0 && b.index[i][static_cast<std::size_t>(c)] >= 0)
          b.cov(b.index[i][static_cast<std::size_t>(r)], b.index[i][static_cast<std::size_t>(c)]) =
              b.anchors[i].covariance(r, c);
    if (b.offset_known[i]) b.cov(b.offset_index(i), b.offset_index(i)) = b.anchors[i].range_offset_variance;
  }
}

}  // namespace

int MapBelief::anchor_of(std::uint16_t id) const {
  for (std::size_t i = 0; i < anchors.size(); ++i)
    if (anchors[i].id == id) return static_cast<int>(i);
  return -1;
}

Eigen::VectorXd MapBelief::mean() const {
  Eigen::VectorXd theta(size());
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      if (index[i][static_cast<std::size_t>(k)] >= 0) theta(index[i][static_cast<std::size_t>(k)]) = anchors[i].position(k);
    theta(offset_index(i)) = offset(static_cast<Eigen::Index>(i));
  }
  return theta;
}

void MapBelief::set_mean(const Eigen::VectorXd& theta) {
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      if (index[i][static_cast<std::size_t>(k)] >= 0) anchors[i].position(k) = theta(index[i][static_cast<std::size_t>(k)]);
    offset(static_cast<Eigen::Index>(i)) = theta(offset_index(i));
  }
}

MapBelief make_belief(const std::vector<AnchorEstimate>& map, double stamp_s, const Eigen::MatrixXd* joint,
                      const std::vector<std::uint16_t>& moving, const RefinerOptions& options) {
  MapBelief b;
  b.anchors = map;
  b.stamp_s = stamp_s;
  index_coordinates(b, moving, options.dimensions);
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
  for (int k = 0; k < b.npos; ++k) b.cov(k, k) += qp;
  for (std::size_t i = 0; i < b.anchors.size(); ++i) b.cov(b.offset_index(i), b.offset_index(i)) += qo;
}

// The offsets' covariance about their mean, M P M with M = I - 1 1^T / n: what a tag sees (its
// own offset takes up their common value).
static Eigen::MatrixXd deviation_covariance(const MapBelief& b) {
  const auto n = static_cast<Eigen::Index>(b.anchors.size());
  const Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / static_cast<double>(n));
  return m * b.cov.bottomRightCorner(n, n) * m;
}

std::vector<CarriedOffset> offsets_of(const MapBelief& b) {
  std::vector<CarriedOffset> out;
  for (std::size_t i = 0; i < b.anchors.size(); ++i)
    out.push_back({b.anchors[i].id, b.offset(static_cast<Eigen::Index>(i)),
                   std::max(b.cov(b.offset_index(i), b.offset_index(i)), 1e-12)});
  return out;
}

std::vector<AnchorEstimate> to_map(const MapBelief& b) {
  std::vector<AnchorEstimate> out = b.anchors;
  const Eigen::MatrixXd dev = deviation_covariance(b);
  for (std::size_t i = 0; i < out.size(); ++i) {
    AnchorEstimate& a = out[i];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const int ir = b.index[i][static_cast<std::size_t>(r)], ic = b.index[i][static_cast<std::size_t>(c)];
        // Held coordinates keep what the map said of them (a moving anchor's, the gauge's zeros).
        if (ir >= 0 && ic >= 0) a.covariance(r, c) = b.cov(ir, ic);
        else if (ir >= 0 || ic >= 0) a.covariance(r, c) = 0.0;
      }
    a.range_offset = b.offset(static_cast<Eigen::Index>(i));
    a.range_offset_variance = std::max(dev(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)), 1e-12);
  }
  return out;
}

}  // namespace uwb::calibration::detail
