// The last search of Method::Robust where clear outliers remain: other places for the suspect
// anchors.
//
// An anchor with two NLOS ranges can sit where those two fit and two clean ones look long; the
// anchors around it bend to suit, so its best place with the others held (the escape of
// robust_search.cpp) is still that one, and a consensus start grown from the clean ranges may never
// reach it. Here each suspect anchor is put, in turn, at each of the few cheapest places its range
// circles (spheres) give, and the whole map is refined from there with a tail that does not pull
// (Bounded). The consensus cost decides, as it does between consensus starts, and every refined
// place joins the candidates that rival_map weighs.
#include "calibrator_impl.hpp"

namespace uwb::calibration {

using namespace detail;

namespace {
constexpr int kPlacesPerSuspect = 4;  // cheapest first (the others held)
constexpr std::size_t kMaxSuspects = 2;  // those with the most clear outliers
}  // namespace

void Calibrator::Impl::collect_suspects(const Problem& p, const LossSpec& loss, const Eigen::VectorXd& xv) {
  const std::size_t n = round.frame.params.size();
  residuals_m(p, xv, search.res, search.solver);
  search.suspect_count.assign(n, 0);
  for (std::size_t k = 0; k < search.res.size(); ++k)
    if (clear_outlier(loss, k)) {
      ++search.suspect_count[static_cast<std::size_t>(round.set.list[k].i)];
      ++search.suspect_count[static_cast<std::size_t>(round.set.list[k].j)];
    }
  search.suspects.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (search.suspect_count[i] > 0) search.suspects.push_back(static_cast<int>(i));
  std::stable_sort(search.suspects.begin(), search.suspects.end(), [&](int a, int b) {
    return search.suspect_count[static_cast<std::size_t>(a)] > search.suspect_count[static_cast<std::size_t>(b)];
  });
}

double Calibrator::Impl::try_suspect_places(const std::vector<AnchorSpec>& anchors, const Problem& p, double tol,
                                            double best, Result& out) {
  const LossSpec loss = final_loss();
  const LossSpec bounded{Loss::Bounded, loss.scale, loss.one_sided};
  const FrameModel& frame = round.frame;
  const Eigen::VectorXd x_from = summary.x;  // every try starts from this solution
  collect_suspects(p, loss, x_from);
  std::vector<int> suspects = search.suspects;
  if (suspects.size() > kMaxSuspects) suspects.resize(kMaxSuspects);
  std::vector<Eigen::Vector3d> from;
  positions_of(frame, x_from.head(frame.nfree), from);
  const double bias = p.with_bias ? x_from(p.bias_index()) : 0.0;
  for (int k : suspects) {
    const std::size_t ku = static_cast<std::size_t>(k);
    candidate_places(frame, round.set.list, bounded, bias, k, from, search.relo);
    std::vector<Eigen::Vector3d> tried{from[ku]};
    for (const CandidatePlace& place : search.relo.candidates) {
      if (static_cast<int>(tried.size()) > kPlacesPerSuspect) break;
      bool near = false;
      for (const auto& t : tried) near = near || (t - place.position).norm() < tol;
      if (near) continue;
      tried.push_back(place.position);
      search.start_points = from;
      search.start_points[ku] = place.position;
      align_to_frame(frame, anchors, search.start_points, round.previous());
      to_params(frame, p, search.start_points, &x_from, search.x_alt);
      const SolveReport r = solve_lm(p, bounded, options.max_iterations, search.x_alt, search.solver);
      out.iterations += r.iterations;
      if (r.singular) continue;
      const double c = consensus_cost(p, loss, search.x_alt, search.solver);
      search.candidates.emplace_back(c, search.x_alt);
      if (c < best - 1e-9) {
        best = c;
        summary.x = search.x_alt;
      }
    }
  }
  return best;
}

}  // namespace uwb::calibration
