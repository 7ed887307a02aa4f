// A start that NLOS ranges cannot bend: the network is grown anchor by anchor from a base
// triangle (3-D: tetrahedron), each anchor placed at the candidate point (where two of its range
// circles / three spheres to placed anchors meet) that most of its ranges agree with. Several
// bases are tried; each gives a start (a point set), ranked by its count of consistent pairs.
#include "frame_model.hpp"
#include "initial_guess.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace uwb::calibration::detail {
namespace {

// An anchor's candidate points come from pairs of its placed partners, shortest ranges first: at
// most this many partners, so at most 15 pairs of circles (spheres) per anchor and step.
constexpr int kMaxPartners = 6;

struct PairTable {
  int n = 0;
  std::vector<double> d;  // mean range (horizontal in 2-D), < 0 when missing
  double at(int a, int b) const { return d[static_cast<std::size_t>(a * n + b)]; }
};

void add_candidates_2d(const Eigen::Vector3d& c1, double r1, const Eigen::Vector3d& c2, double r2,
                       std::vector<Eigen::Vector3d>& out) {
  const Eigen::Vector2d a = c1.head<2>(), b = c2.head<2>();
  const double d = (b - a).norm();
  if (d < 1e-6) return;
  const Eigen::Vector2d e = (b - a) / d;
  const double x = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
  const double h = std::sqrt(std::max(r1 * r1 - x * x, 0.0));
  const Eigen::Vector2d base = a + x * e, perp(-e.y(), e.x());
  out.emplace_back(base.x() + h * perp.x(), base.y() + h * perp.y(), 0.0);
  if (h > 0.0) out.emplace_back(base.x() - h * perp.x(), base.y() - h * perp.y(), 0.0);
}

void add_candidates_3d(const Eigen::Vector3d& c1, double r1, const Eigen::Vector3d& c2, double r2,
                       const Eigen::Vector3d& c3, double r3, std::vector<Eigen::Vector3d>& out) {
  const double d = (c2 - c1).norm();
  if (d < 1e-6) return;
  const Eigen::Vector3d ex = (c2 - c1) / d;
  const double i = ex.dot(c3 - c1);
  Eigen::Vector3d ey = c3 - c1 - i * ex;
  const double j = ey.norm();
  if (j < 1e-6) return;
  ey /= j;
  const Eigen::Vector3d ez = ex.cross(ey);
  const double x = (r1 * r1 - r2 * r2 + d * d) / (2.0 * d);
  const double y = (r1 * r1 - r3 * r3 + i * i + j * j) / (2.0 * j) - i * x / j;
  const double z = std::sqrt(std::max(r1 * r1 - x * x - y * y, 0.0));
  const Eigen::Vector3d base = c1 + x * ex + y * ey;
  out.push_back(base + z * ez);
  if (z > 0.0) out.push_back(base - z * ez);
}

// The unplaced anchor best placed next: every candidate position from pairs (2-D) or triples
// (3-D) of its placed partners, scored by how many of its ranges to placed anchors agree within
// tol (then by their squared error). Returns false when none can be placed.
bool best_placement(const PairTable& t, int dims, double tol, const std::vector<char>& placed,
                    const std::vector<Eigen::Vector3d>& pos, int& best_u, Eigen::Vector3d& best_p) {
  const int n = t.n;
  std::vector<Eigen::Vector3d> cand;
  std::vector<std::pair<double, int>> partners;
  int best_support = -1;
  double best_ss = 0.0;
  best_u = -1;
  for (int u = 0; u < n; ++u) {
    if (placed[static_cast<std::size_t>(u)]) continue;
    partners.clear();
    for (int v = 0; v < n; ++v)
      if (placed[static_cast<std::size_t>(v)] && t.at(u, v) >= 0.0) partners.emplace_back(t.at(u, v), v);
    if (static_cast<int>(partners.size()) < dims) continue;
    std::sort(partners.begin(), partners.end());
    const int m = std::min<int>(kMaxPartners, static_cast<int>(partners.size()));
    cand.clear();
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j) {
        const auto& [ri, vi] = partners[static_cast<std::size_t>(i)];
        const auto& [rj, vj] = partners[static_cast<std::size_t>(j)];
        if (dims == 2) {
          add_candidates_2d(pos[static_cast<std::size_t>(vi)], ri, pos[static_cast<std::size_t>(vj)], rj, cand);
          continue;
        }
        for (int k = j + 1; k < m; ++k) {
          const auto& [rk, vk] = partners[static_cast<std::size_t>(k)];
          add_candidates_3d(pos[static_cast<std::size_t>(vi)], ri, pos[static_cast<std::size_t>(vj)], rj,
                            pos[static_cast<std::size_t>(vk)], rk, cand);
        }
      }
    for (const auto& p : cand) {
      int support = 0;
      double ss = 0.0;
      for (const auto& [r, v] : partners) {
        const double e = (p - pos[static_cast<std::size_t>(v)]).norm() - r;
        if (std::abs(e) <= tol) {
          ++support;
          ss += e * e;
        }
      }
      if (support > best_support || (support == best_support && ss < best_ss)) {
        best_support = support;
        best_ss = ss;
        best_u = u;
        best_p = p;
      }
    }
  }
  return best_u >= 0;
}

// Pairs whose range agrees with the point set within tol, and their squared error.
int count_consistent(const PairTable& t, double tol, const std::vector<Eigen::Vector3d>& pos, double& inlier_ss) {
  int consistent = 0;
  inlier_ss = 0.0;
  for (int u = 0; u < t.n; ++u)
    for (int v = u + 1; v < t.n; ++v) {
      if (t.at(u, v) < 0.0) continue;
      const double e = (pos[static_cast<std::size_t>(u)] - pos[static_cast<std::size_t>(v)]).norm() - t.at(u, v);
      if (std::abs(e) <= tol) {
        ++consistent;
        inlier_ss += e * e;
      }
    }
  return consistent;
}

// Grows a point set from `base`; returns the number of consistent pairs (-1 if stuck).
int grow(const PairTable& t, int dims, double tol, const std::vector<int>& base, std::vector<Eigen::Vector3d>& pos,
         double& inlier_ss) {
  const int n = t.n;
  std::vector<char> placed(static_cast<std::size_t>(n), 0);
  pos.assign(static_cast<std::size_t>(n), Eigen::Vector3d::Zero());
  // Base simplex.
  const int a = base[0], b = base[1], c = base[2];
  const double dab = t.at(a, b), dac = t.at(a, c), dbc = t.at(b, c);
  pos[static_cast<std::size_t>(b)] = Eigen::Vector3d(dab, 0, 0);
  const double cx = (dac * dac - dbc * dbc + dab * dab) / (2.0 * dab);
  pos[static_cast<std::size_t>(c)] = Eigen::Vector3d(cx, std::sqrt(std::max(dac * dac - cx * cx, 0.0)), 0);
  placed[static_cast<std::size_t>(a)] = placed[static_cast<std::size_t>(b)] = placed[static_cast<std::size_t>(c)] = 1;
  int nplaced = 3;
  if (dims == 3) {
    std::vector<Eigen::Vector3d> cand;
    const int e = base[3];
    add_candidates_3d(pos[static_cast<std::size_t>(a)], t.at(a, e), pos[static_cast<std::size_t>(b)], t.at(b, e),
                      pos[static_cast<std::size_t>(c)], t.at(c, e), cand);
    if (cand.empty()) return -1;
    pos[static_cast<std::size_t>(e)] = cand[0];
    placed[static_cast<std::size_t>(e)] = 1;
    ++nplaced;
  }
  while (nplaced < n) {
    int u = -1;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    if (!best_placement(t, dims, tol, placed, pos, u, p)) return -1;
    pos[static_cast<std::size_t>(u)] = p;
    placed[static_cast<std::size_t>(u)] = 1;
    ++nplaced;
  }
  return count_consistent(t, tol, pos, inlier_ss);
}

// The round as a table of inverse-variance-weighted mean distances (minus the bias, in 2-D
// projected onto the plane); -1 where a pair has no range.
PairTable pair_table(const std::vector<AnchorSpec>& anchors, int dims, const MeasurementSet& set, double bias) {
  const int n = static_cast<int>(anchors.size());
  PairTable t;
  t.n = n;
  t.d.assign(static_cast<std::size_t>(n * n), 0.0);
  std::vector<double> w(static_cast<std::size_t>(n * n), 0.0);
  for (const auto& m : set.list) {
    const double wi = 1.0 / (m.sigma * m.sigma);
    for (const auto idx : {m.i * n + m.j, m.j * n + m.i}) {
      t.d[static_cast<std::size_t>(idx)] += wi * (m.d - bias);
      w[static_cast<std::size_t>(idx)] += wi;
    }
  }
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const std::size_t idx = static_cast<std::size_t>(a * n + b);
      if (w[idx] <= 0.0) {
        t.d[idx] = -1.0;
        continue;
      }
      double d = t.d[idx] / w[idx];
      if (dims == 2) {
        const double dz = planar_height(anchors[static_cast<std::size_t>(a)]) - planar_height(anchors[static_cast<std::size_t>(b)]);
        d = std::sqrt(std::max(d * d - dz * dz, 0.0));
      }
      t.d[idx] = d;
    }
  return t;
}

// Anchors by how many ranged partners they have, most first (stable).
std::vector<int> by_degree(const PairTable& t) {
  std::vector<int> order(static_cast<std::size_t>(t.n));
  for (int i = 0; i < t.n; ++i) order[static_cast<std::size_t>(i)] = i;
  std::vector<int> degree(static_cast<std::size_t>(t.n), 0);
  for (int a = 0; a < t.n; ++a)
    for (int b = 0; b < t.n; ++b)
      if (a != b && t.at(a, b) >= 0.0) ++degree[static_cast<std::size_t>(a)];
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    return degree[static_cast<std::size_t>(x)] > degree[static_cast<std::size_t>(y)];
  });
  return order;
}

// 3-D: the anchor highest above the base triangle (a, b, c), or -1.
int base_apex(const PairTable& t, int a, int b, int c) {
  int e = -1;
  double best_h = 0.0;
  for (int v = 0; v < t.n; ++v) {
    if (v == a || v == b || v == c || t.at(a, v) <= 0.0 || t.at(b, v) <= 0.0 || t.at(c, v) <= 0.0) continue;
    std::vector<Eigen::Vector3d> cand;
    const Eigen::Vector3d pb(t.at(a, b), 0, 0);
    const double cx = (t.at(a, c) * t.at(a, c) - t.at(b, c) * t.at(b, c) + t.at(a, b) * t.at(a, b)) / (2.0 * t.at(a, b));
    const Eigen::Vector3d pc(cx, std::sqrt(std::max(t.at(a, c) * t.at(a, c) - cx * cx, 0.0)), 0);
    add_candidates_3d(Eigen::Vector3d::Zero(), t.at(a, v), pb, t.at(b, v), pc, t.at(c, v), cand);
    if (!cand.empty() && std::abs(cand[0].z()) > best_h) {
      best_h = std::abs(cand[0].z());
      e = v;
    }
  }
  return e;
}

// The base grown from anchor a: the farthest b, the c spanning the largest triangle (and in 3-D
// the apex e). False when a has no such partners.
bool base_from(const PairTable& t, int dims, int a, std::vector<int>& base) {
  int b = -1;
  for (int v = 0; v < t.n; ++v)
    if (v != a && t.at(a, v) > 0.0 && (b < 0 || t.at(a, v) > t.at(a, b))) b = v;
  if (b < 0) return false;
  int c = -1;
  double best_area = 0.0;
  for (int v = 0; v < t.n; ++v) {
    if (v == a || v == b || t.at(a, v) <= 0.0 || t.at(b, v) <= 0.0) continue;
    const double x = t.at(a, b), y = t.at(a, v), z = t.at(b, v);
    const double s = 0.5 * (x + y + z);
    const double area2 = s * (s - x) * (s - y) * (s - z);
    if (area2 > best_area) {
      best_area = area2;
      c = v;
    }
  }
  if (c < 0) return false;
  base = {a, b, c};
  if (dims == 2) return true;
  const int e = base_apex(t, a, b, c);
  if (e < 0) return false;
  base.push_back(e);
  return true;
}

}  // namespace

bool consensus_starts(const std::vector<AnchorSpec>& anchors, int dims, const MeasurementSet& set,
                              double bias, double tolerance_m, int max_bases,
                              std::vector<std::vector<Eigen::Vector3d>>& sets) {
  sets.clear();
  const int n = static_cast<int>(anchors.size());
  const PairTable t = pair_table(anchors, dims, set, bias);
  // Bases: for the best-connected anchors a, the farthest b, then the c (and e) spanning most.
  const std::vector<int> order = by_degree(t);
  std::vector<std::pair<std::pair<int, double>, std::size_t>> ranked;  // (score, ss), index into sets
  std::vector<Eigen::Vector3d> pos;
  std::vector<int> base;
  for (int k = 0; k < std::min(max_bases, n); ++k) {
    if (!base_from(t, dims, order[static_cast<std::size_t>(k)], base)) continue;
    double ss = 0.0;
    const int score = grow(t, dims, tolerance_m, base, pos, ss);
    if (score < 0) continue;
    ranked.push_back({{-score, ss}, sets.size()});
    sets.push_back(pos);
  }
  // Most consistent pairs first.
  std::sort(ranked.begin(), ranked.end());
  std::vector<std::vector<Eigen::Vector3d>> sorted;
  sorted.reserve(sets.size());
  for (const auto& r : ranked) sorted.push_back(std::move(sets[r.second]));
  sets.swap(sorted);
  return !sets.empty();
}

}  // namespace uwb::calibration::detail
