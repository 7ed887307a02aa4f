#include "relocalization.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace uwb::calibration::detail {
namespace {

constexpr std::size_t kMaxPartners = 8;  // candidates come from the nearest partners' circles

double anchor_cost(const std::vector<Measurement>& meas, const std::vector<int>& mine, const LossSpec& loss,
                   double bias, int k, const Eigen::Vector3d& pk, const std::vector<Eigen::Vector3d>& pos) {
  double c = 0.0;
  for (int idx : mine) {
    const Measurement& m = meas[static_cast<std::size_t>(idx)];
    const int other = m.i == k ? m.j : m.i;
    const double dist = (pk - pos[static_cast<std::size_t>(other)]).norm();
    c += evaluate_loss(loss, (m.d - dist - bias) / m.sigma).rho;
  }
  return c;
}

void circle_candidates(const Eigen::Vector3d& c1, double r1, const Eigen::Vector3d& c2, double r2, double z,
                       std::vector<Eigen::Vector3d>& out) {
  const Eigen::Vector2d a = c1.head<2>(), b = c2.head<2>();
  const double d = (b - a).norm();
  if (d < 1e-9) return;
  const Eigen::Vector2d e = (b - a) / d;
  const double x = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
  const double h2 = r1 * r1 - x * x;
  const Eigen::Vector2d base = a + x * e;
  if (h2 <= 0.0) {
    out.emplace_back(base.x(), base.y(), z);
    return;
  }
  const double h = std::sqrt(h2);
  const Eigen::Vector2d perp(-e.y(), e.x());
  out.emplace_back(base.x() + h * perp.x(), base.y() + h * perp.y(), z);
  out.emplace_back(base.x() - h * perp.x(), base.y() - h * perp.y(), z);
}

void sphere_candidates(const Eigen::Vector3d& c1, double r1, const Eigen::Vector3d& c2, double r2,
                       const Eigen::Vector3d& c3, double r3, std::vector<Eigen::Vector3d>& out) {
  const Eigen::Vector3d ex0 = c2 - c1;
  const double d = ex0.norm();
  if (d < 1e-9) return;
  const Eigen::Vector3d ex = ex0 / d;
  const double i = ex.dot(c3 - c1);
  Eigen::Vector3d ey = c3 - c1 - i * ex;
  const double j = ey.norm();
  if (j < 1e-9) return;
  ey /= j;
  const Eigen::Vector3d ez = ex.cross(ey);
  const double x = (r1 * r1 - r2 * r2 + d * d) / (2.0 * d);
  const double y = (r1 * r1 - r3 * r3 + i * i + j * j) / (2.0 * j) - i * x / j;
  const double z2 = r1 * r1 - x * x - y * y;
  const Eigen::Vector3d base = c1 + x * ex + y * ey;
  if (z2 <= 0.0) {
    out.push_back(base);
    return;
  }
  const double z = std::sqrt(z2);
  out.push_back(base + z * ez);
  out.push_back(base - z * ez);
}

}  // namespace

void candidate_places(const FrameModel& frame, const std::vector<Measurement>& meas, const LossSpec& loss,
                      double bias, int k, const std::vector<Eigen::Vector3d>& pos, RelocalizationWorkspace& ws) {
  const std::size_t n = pos.size();
  ws.by_anchor.assign(n, {});
  for (std::size_t m = 0; m < meas.size(); ++m) {
    ws.by_anchor[static_cast<std::size_t>(meas[m].i)].push_back(static_cast<int>(m));
    ws.by_anchor[static_cast<std::size_t>(meas[m].j)].push_back(static_cast<int>(m));
  }
  ws.candidates.clear();
  if (frame.params[static_cast<std::size_t>(k)].nfree == 0 && !frame.fixed.empty()) return;  // fixed: stays
  const auto& mine = ws.by_anchor[static_cast<std::size_t>(k)];
  std::vector<std::pair<double, int>> partners;  // (range, measurement index), nearest first
  for (int idx : mine) partners.emplace_back(meas[static_cast<std::size_t>(idx)].d - bias, idx);
  std::sort(partners.begin(), partners.end());
  std::vector<char> used(n, 0);
  std::vector<std::pair<int, double>> near;  // (partner anchor, horizontal or full radius), one per partner
  for (const auto& [d, idx] : partners) {
    const Measurement& m = meas[static_cast<std::size_t>(idx)];
    const int other = m.i == k ? m.j : m.i;
    if (used[static_cast<std::size_t>(other)]) continue;
    used[static_cast<std::size_t>(other)] = 1;
    double r = std::max(d, 0.0);
    if (frame.dims == 2) {
      const double dz = pos[static_cast<std::size_t>(k)].z() - pos[static_cast<std::size_t>(other)].z();
      r = std::sqrt(std::max(r * r - dz * dz, 0.0));
    }
    near.emplace_back(other, r);
    if (near.size() >= kMaxPartners) break;
  }
  std::vector<Eigen::Vector3d> places;
  const double z = pos[static_cast<std::size_t>(k)].z();
  for (std::size_t a = 0; a < near.size(); ++a)
    for (std::size_t b = a + 1; b < near.size(); ++b) {
      const auto& pa = pos[static_cast<std::size_t>(near[a].first)];
      const auto& pb = pos[static_cast<std::size_t>(near[b].first)];
      if (frame.dims == 2) {
        circle_candidates(pa, near[a].second, pb, near[b].second, z, places);
      } else {
        for (std::size_t c = b + 1; c < near.size(); ++c)
          sphere_candidates(pa, near[a].second, pb, near[b].second, pos[static_cast<std::size_t>(near[c].first)],
                            near[c].second, places);
      }
    }
  for (const auto& c : places) ws.candidates.push_back({anchor_cost(meas, mine, loss, bias, k, c, pos), c});
  std::stable_sort(ws.candidates.begin(), ws.candidates.end(),
                   [](const CandidatePlace& a, const CandidatePlace& b) { return a.cost < b.cost; });
}

namespace {

double own_cost(const std::vector<Measurement>& meas, const LossSpec& loss, double bias, int k,
                const std::vector<Eigen::Vector3d>& pos, const RelocalizationWorkspace& ws) {
  return anchor_cost(meas, ws.by_anchor[static_cast<std::size_t>(k)], loss, bias, k, pos[static_cast<std::size_t>(k)],
                     pos);
}

}  // namespace

int relocalize_anchors(const FrameModel& frame, const std::vector<Measurement>& meas, const LossSpec& loss,
                       double bias, const std::vector<int>& suspects, std::vector<Eigen::Vector3d>& pos,
                       RelocalizationWorkspace& ws) {
  int moved = 0;
  for (int k : suspects) {
    candidate_places(frame, meas, loss, bias, k, pos, ws);
    if (ws.candidates.empty()) continue;
    const double current = own_cost(meas, loss, bias, k, pos, ws);
    const CandidatePlace& best = ws.candidates.front();
    if (best.cost < current - 1.0 && (best.position - pos[static_cast<std::size_t>(k)]).norm() > 1e-3) {
      pos[static_cast<std::size_t>(k)] = best.position;
      ++moved;
    }
  }
  return moved;
}

}  // namespace uwb::calibration::detail
