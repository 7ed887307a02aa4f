#include "taped_matrix.hpp"

#include <algorithm>
#include <cmath>

#include "replay.hpp"
#include "uwb/localization/localizer.hpp"
#include "rigid_alignment.hpp"
#include "taped_map_session.hpp"

namespace uwb::real_data {
namespace {

// The final map's frame removed: the fixes moved by the rigid motion of its anchors onto the truth.
double frame_removed(const Run& run, const std::vector<calibration::AnchorEstimate>& map,
                     const std::vector<Eigen::Vector2d>& fixes) {
  std::vector<Eigen::Vector2d> m, t;
  for (const auto& a : map) {
    m.push_back(a.position.head<2>());
    t.push_back(run.anchors.at(a.id).head<2>());
  }
  const test::Rigid2d onto_truth = test::rigid_alignment_2d(m, t);
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < fixes.size(); ++i)
    if (fixes[i].allFinite()) {
      sum += (onto_truth.apply(fixes[i]) - run.updates[i].truth.head<2>()).norm();
      ++n;
    }
  return sum / std::max(1, n);
}

// The mean error (survey frame) of the updates stamped in [from, to) fixed on `map`.
double mean_error_on(const Run& run, const std::vector<calibration::AnchorEstimate>& map, double from_s, double to_s,
                     const test::Rigid2d& into_survey, const localization::Options& options) {
  const localization::Localizer localizer(options);
  double sum = 0.0;
  int n = 0;
  for (const TagUpdate& u : run.updates) {
    if (u.stamp_s < from_s || u.stamp_s >= to_s) continue;
    std::vector<localization::AnchorRange> ranges = u.ranges;
    use_map(map, ranges);
    const localization::Fix f = localizer.solve(ranges, localization::OffsetPrior{0.0, localization::kFreeOffset});
    if (!f.ok) continue;
    sum += (f.position.head<2>() - into_survey.apply(u.truth.head<2>())).norm();
    ++n;
  }
  return n ? sum / n : 0.0;
}

void score_map_steps(const Run& run, const TapedMapSession& session, const test::Rigid2d& into_survey,
                     const localization::Options& options, TapedScore& s) {
  const auto& h = session.history();
  for (std::size_t k = 1; k < h.size(); ++k) {
    const double from = h[k].from_s, to = from + 5.0;
    const double step = mean_error_on(run, h[k].map, from, to, into_survey, options) -
                        mean_error_on(run, h[k - 1].map, from, to, into_survey, options);
    s.worst_map_step_m = std::max(s.worst_map_step_m, step);
    s.maps_worse += step > 0.0 ? 1 : 0;
  }
}

}  // namespace

TapedScore run_taped_case(const Run& run, const TapedCase& c) {
  const auto taped = taped_map(run, c.tape_m, 1.5 * c.tape_m, c.seed);
  calibration::RefinerOptions ro = lias_refiner_options();
  ro.tag_dimensions = c.dimensions;
  TapedMapSession session(taped, ro, c.refine ? 5.0 : 1e9, c.trial);
  ReplayConfig config = lias_node_config(c.dimensions);
  config.map_for = session.hook();
  const test::Rigid2d into_survey = survey_frame(run, taped);
  std::vector<Eigen::Vector2d> fixes(run.updates.size(), Eigen::Vector2d::Constant(NAN));
  TapedScore s;
  int in_third[3] = {0, 0, 0};
  config.on_fix = [&](std::size_t i, const TagUpdate& u, const localization::Fix& f) {
    if (!f.ok) return;
    const Eigen::Vector2d e = f.position.head<2>() - into_survey.apply(u.truth.head<2>());
    const auto third = static_cast<std::size_t>(3 * i / run.updates.size());
    s.third[third] += e.norm();
    ++in_third[third];
    s.mean_m += e.norm();
    ++s.fixes;
    s.covered += std::fabs(e.x()) <= 3.0 * std::sqrt(f.covariance(0, 0)) &&
                 std::fabs(e.y()) <= 3.0 * std::sqrt(f.covariance(1, 1));
    fixes[i] = f.position.head<2>();
  };
  replay(run, config);
  for (int k = 0; k < 3; ++k) s.third[k] /= std::max(1, in_third[k]);
  s.mean_m /= std::max(1, s.fixes);
  s.covered /= std::max(1, s.fixes);
  s.updates = static_cast<int>(run.updates.size());
  s.frame_removed_m = frame_removed(run, session.map(), fixes);
  s.shape_before_m = aligned_anchor_error(run, taped);
  s.shape_after_m = aligned_anchor_error(run, session.map());
  s.maps = session.maps_published();
  score_map_steps(run, session, into_survey, config.options, s);
  return s;
}

}  // namespace uwb::real_data
