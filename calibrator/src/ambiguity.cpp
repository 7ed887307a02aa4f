// Outliers the round suspects but cannot locate. With refuse_ambiguous_outliers the round is
// refused; otherwise the best map is published, each suspect anchor's covariance grown by the
// alternative placement (a rival map) or by the size of the disagreement (an unchecked outlier),
// and a note names them.
#include "calibrator_impl.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace uwb::calibration {

using namespace detail;

bool Calibrator::Impl::note_ambiguity(const std::string& why) {
  if (options.refuse_ambiguous_outliers) return true;
  if (ambiguity.why.empty()) ambiguity.why = why;
  return false;
}

// Grows anchor i's covariance by radius^2 along each of its free directions.
void Calibrator::Impl::grow_anchor(std::size_t i, double radius_m) {
  const AnchorParam& a = round.frame.params[i];
  for (int c = 0; c < a.nfree; ++c)
    ambiguity.growth[i] += radius_m * radius_m * a.basis.col(c) * a.basis.col(c).transpose();
}

// A clear outlier (beyond 4/3 of the loss scale, 4 sigma by default, and min_outlier_m) is only identified when the kept ranges of its two
// anchors are checked by others: a kept pair with redundancy ~0 could be the NLOS one instead.
std::string Calibrator::Impl::ambiguous_outlier(const std::vector<AnchorSpec>& anchors, const detail::Problem& p,
                                                const detail::LossSpec& loss, const Eigen::VectorXd& xv,
                                                const Eigen::MatrixXd& hinv) {
  const std::size_t n = anchors.size();
  residuals_m(p, xv, search.res, search.solver);
  std::vector<char> near_outlier(n, 0);
  std::vector<std::pair<int, int>> outliers;
  std::vector<double> worst_outlier(n, 0.0);  // per anchor: its longest clear outlier, metres
  for (std::size_t k = 0; k < search.res.size(); ++k) {
    const Measurement& m = round.set.list[k];
    if (clear_outlier(loss, k)) {
      near_outlier[static_cast<std::size_t>(m.i)] = near_outlier[static_cast<std::size_t>(m.j)] = 1;
      outliers.emplace_back(std::min(m.i, m.j), std::max(m.i, m.j));
      for (int a : {m.i, m.j})
        worst_outlier[static_cast<std::size_t>(a)] = std::max(worst_outlier[static_cast<std::size_t>(a)], std::abs(search.res[k]));
    }
  }
  if (outliers.empty()) return {};
  // An anchor most of whose pairs disagree: the few that agree fix it, but so might another few
  // (NLOS ranges from the same anchor can meet at a wrong point as well as the clean ones at the
  // right one), and nothing tells the two apart.
  std::map<std::pair<int, int>, char> pair_state;  // 1: kept, 2: a clear outlier
  for (std::size_t k = 0; k < search.res.size(); ++k) {
    const Measurement& m = round.set.list[k];
    char& st = pair_state[{std::min(m.i, m.j), std::max(m.i, m.j)}];
    st = std::max<char>(st, is_discounted(loss, search.res[k] / m.sigma) ? 2 : 1);
  }
  std::vector<int> kept_pairs(n, 0), outlier_pairs(n, 0);
  for (const auto& [key, st] : pair_state) {
    auto& count = st == 2 ? outlier_pairs : kept_pairs;
    ++count[static_cast<std::size_t>(key.first)];
    ++count[static_cast<std::size_t>(key.second)];
  }
  for (std::size_t i = 0; i < n; ++i) {
    // (Anchors with fewer than dims + 2 pairs are left to the redundancy check below.)
    if (outlier_pairs[i] + kept_pairs[i] < round.frame.dims + 2) continue;
    if (outlier_pairs[i] < 2 || outlier_pairs[i] < kept_pairs[i]) continue;
    const int total = outlier_pairs[i] + kept_pairs[i];
    grow_anchor(i, worst_outlier[i]);
    return "ambiguous outlier: anchor " + std::to_string(anchors[i].id) + ": " + std::to_string(outlier_pairs[i]) +
           " of its " + std::to_string(total) + " ranged pairs disagree with the others (NLOS?); the remaining " +
           std::to_string(kept_pairs[i]) + " are too few to tell which ranges are wrong; add anchors or ranges";
  }
  leverages(p, loss, xv, hinv, search.lev, search.solver);
  std::map<std::pair<int, int>, double> pair_leverage;
  for (std::size_t k = 0; k < search.res.size(); ++k) {
    const Measurement& m = round.set.list[k];
    if (!near_outlier[static_cast<std::size_t>(m.i)] && !near_outlier[static_cast<std::size_t>(m.j)]) continue;
    if (is_discounted(loss, search.res[k] / m.sigma)) continue;
    pair_leverage[{std::min(m.i, m.j), std::max(m.i, m.j)}] += search.lev[k];
  }
  for (const auto& [key, h] : pair_leverage) {
    if (1.0 - h < options.min_redundancy) {
      const auto& o = outliers.front();
      for (int a : {o.first, o.second}) grow_anchor(static_cast<std::size_t>(a), worst_outlier[static_cast<std::size_t>(a)]);
      return "ambiguous outlier: the range " + std::to_string(anchors[static_cast<std::size_t>(o.first)].id) + "-" +
             std::to_string(anchors[static_cast<std::size_t>(o.second)].id) +
             " disagrees with the others (NLOS?) but the network has too few redundant ranges to tell which "
             "range is wrong (pair " + std::to_string(anchors[static_cast<std::size_t>(key.first)].id) + "-" +
             std::to_string(anchors[static_cast<std::size_t>(key.second)].id) +
             " is unchecked); add anchors or ranges";
    }
  }
  return {};
}

namespace {
constexpr double kNegligibleGrowthM = 1e-3;  // an anchor moved less than this by the rival map is not named
}  // namespace

// Outliers the round suspects but cannot locate: the map is published, with each suspect
// anchor's covariance grown by the alternative placement (rival map) or by the size of the
// disagreement (an unchecked outlier), and a note that names them.
void Calibrator::Impl::grow_for_ambiguity(const std::vector<AnchorSpec>& anchors, Result& out) const {
  if (ambiguity.why.empty()) return;
  std::string who;
  for (std::size_t i = 0; i < ambiguity.growth.size() && i < out.anchors.size(); ++i) {
    if (std::sqrt(ambiguity.growth[i].trace()) < kNegligibleGrowthM) continue;
    out.anchors[i].covariance += ambiguity.growth[i];
    who += (who.empty() ? "" : ", ") + std::to_string(anchors[i].id) + " (+-" + fmt_m(std::sqrt(ambiguity.growth[i].trace())) + ")";
  }
  out.notes.push_back(ambiguity.why + (who.empty() ? "" : "; covariance grown for anchor(s) " + who));
}

}  // namespace uwb::calibration
