#include "graph_checks.hpp"

#include <Eigen/Dense>

#include <numeric>
#include <random>
#include <set>

namespace uwb::calibration::detail {
namespace {

int find(std::vector<int>& parent, int x) {
  while (parent[static_cast<std::size_t>(x)] != x) {
    parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    x = parent[static_cast<std::size_t>(x)];
  }
  return x;
}

std::string id_list(const std::vector<AnchorSpec>& anchors, const std::vector<int>& idx) {
  std::string s;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    if (k) s += ", ";
    s += std::to_string(anchors[static_cast<std::size_t>(idx[k])].id);
  }
  return s;
}

}  // namespace

bool check_graph(const std::vector<AnchorSpec>& anchors, const FrameModel& frame,
                 const MeasurementSet& set, GraphStats& stats, std::string& reason) {
  const int n = static_cast<int>(anchors.size());
  std::vector<char> is_fixed(anchors.size(), 0);
  for (int i : frame.fixed) is_fixed[static_cast<std::size_t>(i)] = 1;
  std::vector<char> seen(anchors.size() * anchors.size(), 0);
  std::vector<std::vector<int>> partners(anchors.size());
  std::vector<int> parent(anchors.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t k = 1; k < frame.fixed.size(); ++k)
    parent[static_cast<std::size_t>(find(parent, frame.fixed[k]))] = find(parent, frame.fixed[0]);
  stats = GraphStats{};
  for (const auto& m : set.list) {
    const int a = std::min(m.i, m.j), b = std::max(m.i, m.j);
    char& s = seen[static_cast<std::size_t>(a * n + b)];
    if (s) continue;
    s = 1;
    ++stats.unique_pairs;
    partners[static_cast<std::size_t>(a)].push_back(b);
    partners[static_cast<std::size_t>(b)].push_back(a);
    if (!(is_fixed[static_cast<std::size_t>(a)] && is_fixed[static_cast<std::size_t>(b)])) ++stats.constraining_pairs;
    parent[static_cast<std::size_t>(find(parent, a))] = find(parent, b);
  }
  // Connectivity.
  std::vector<std::vector<int>> comps;
  std::vector<int> comp_of(anchors.size(), -1);
  for (int i = 0; i < n; ++i) {
    const int r = find(parent, i);
    if (comp_of[static_cast<std::size_t>(r)] < 0) {
      comp_of[static_cast<std::size_t>(r)] = static_cast<int>(comps.size());
      comps.emplace_back();
    }
    comps[static_cast<std::size_t>(comp_of[static_cast<std::size_t>(r)])].push_back(i);
  }
  if (comps.size() > 1) {
    reason = "the range graph is disconnected (" + std::to_string(comps.size()) + " groups): ";
    for (std::size_t c = 0; c < comps.size(); ++c) {
      if (c) reason += " | ";
      reason += "{" + id_list(anchors, comps[c]) + "}";
    }
    reason += "; no range links these groups";
    return false;
  }
  if (stats.constraining_pairs < frame.nfree) {
    reason = "too few pairs to be rigid: " + std::to_string(stats.constraining_pairs) +
             " ranged pairs for " + std::to_string(frame.nfree) +
             " free coordinates (a rigid network of " + std::to_string(n) + " anchors in " +
             std::to_string(frame.dims) + "-D needs at least " + std::to_string(frame.nfree) + ")";
    return false;
  }
  for (int i = 0; i < n; ++i) {
    const int need = frame.params[static_cast<std::size_t>(i)].nfree;
    const int have = static_cast<int>(partners[static_cast<std::size_t>(i)].size());
    if (have < need) {
      reason = "too few pairs to be rigid: anchor " + std::to_string(anchors[static_cast<std::size_t>(i)].id) +
               " has ranges to " + std::to_string(have) + " anchor(s) but " + std::to_string(need) +
               " free coordinates";
      return false;
    }
  }
  return true;
}

bool generically_rigid(const FrameModel& frame, const MeasurementSet& set) {
  const int nf = frame.nfree;
  if (nf == 0) return true;
  // A cheap fixed pseudo-random configuration (an LCG: mt19937's seeding costs more than the check).
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  Eigen::VectorXd q(nf);
  for (int k = 0; k < nf; ++k) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    q(k) = -10.0 + 20.0 * static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  }
  std::vector<Eigen::Vector3d> p;
  positions_of(frame, q, p);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(nf, nf);
  int idx[6];
  double val[6];
  for (const auto& m : set.list) {
    Eigen::Vector3d d = p[static_cast<std::size_t>(m.i)] - p[static_cast<std::size_t>(m.j)];
    if (d.norm() < 1e-9) continue;
    d.normalize();
    const auto& a = frame.params[static_cast<std::size_t>(m.i)];
    const auto& b = frame.params[static_cast<std::size_t>(m.j)];
    int cnt = 0;
    for (int k = 0; k < a.nfree; ++k) {
      idx[cnt] = a.offset + k;
      val[cnt++] = a.basis.col(k).dot(d);
    }
    for (int k = 0; k < b.nfree; ++k) {
      idx[cnt] = b.offset + k;
      val[cnt++] = -b.basis.col(k).dot(d);
    }
    for (int s = 0; s < cnt; ++s)
      for (int t = 0; t < cnt; ++t) h(idx[s], idx[t]) += val[s] * val[t];
  }
  Eigen::LLT<Eigen::MatrixXd> llt(h);
  if (llt.info() != Eigen::Success) return false;
  const auto& l = llt.matrixLLT();
  for (int k = 0; k < nf; ++k)
    if (l(k, k) * l(k, k) < 1e-9 * std::max(h(k, k), 1e-300)) return false;
  return true;
}

}  // namespace uwb::calibration::detail
