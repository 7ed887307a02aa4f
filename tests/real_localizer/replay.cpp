#include "replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "uwb/localization/localizer.hpp"

namespace uwb::real_data {
namespace {

localization::OffsetPrior prior_for(const ReplayConfig& config,
                                    const localization::TagOffsetTracker& tracker,
                                    const TagUpdate& u) {
  localization::OffsetPrior p;
  if (config.offset == TagOffset::kPerUpdate) {
    p.variance_m2 = config.tracker.initial_sigma_m * config.tracker.initial_sigma_m;
  } else if (config.offset == TagOffset::kTracked || config.offset == TagOffset::kTrackedPriorOnly) {
    p = tracker.prior(u.tag, u.stamp_s);
  }
  return p;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * (values.size() - 1) + 0.5)];
}

std::vector<localization::AnchorOffsetLearner::MapAnchor> map_of(const Run& run) {
  std::vector<localization::AnchorOffsetLearner::MapAnchor> map;
  for (const auto& [id, p] : run.anchors) {
    const auto it = run.anchor_offsets.find(id);
    const Run::Offset o = it == run.anchor_offsets.end() ? Run::Offset{} : it->second;
    map.push_back({id, o.m, o.variance_m2});
  }
  return map;
}

}  // namespace

Score replay(const Run& run, const ReplayConfig& config) {
  const localization::Localizer localizer(config.options);
  localization::TagOffsetTracker tracker(config.tracker);
  localization::AnchorOffsetLearner learner(config.learner);
  learner.set_map(map_of(run));
  const int dims = config.options.dimensions;
  Score score;
  std::vector<double> horizontal, sigma_z, late;
  const std::size_t late_from = config.late_from ? config.late_from : 2 * run.updates.size() / 3;
  int covered[3] = {0, 0, 0};
  double offset_sum = 0.0;
  std::vector<localization::AnchorRange> ranges;
  for (std::size_t index = 0; index < run.updates.size(); ++index) {
    const TagUpdate& u = run.updates[index];
    ranges = u.ranges;
    for (auto& r : ranges) {
      const auto it = config.known_anchor_offsets.find(r.anchor_id);
      if (it != config.known_anchor_offsets.end()) r.range_offset_m += it->second;
    }
    if (config.map_for)
      if (const auto changed = config.map_for(index, u, ranges)) learner.set_map(*changed);
    if (config.learn_anchor_offsets) learner.apply(ranges, u.stamp_s);
    const localization::OffsetPrior prior = prior_for(config, tracker, u);
    const localization::Fix fix = config.offset == TagOffset::kTracked
                                      ? localization::solve_tracked(localizer, config.tracker, ranges, prior)
                                      : localizer.solve(ranges, prior);
    if (config.offset == TagOffset::kTracked || config.offset == TagOffset::kTrackedPriorOnly)
      tracker.update(u.tag, u.stamp_s, fix, dims);
    if (config.learn_anchor_offsets && (!config.learn_from || config.learn_from(index, u))) {
      learner.learn(u.tag, u.stamp_s, ranges, fix, config.options);
    }
    if (config.on_fix) config.on_fix(index, u, fix);
    if (config.score && !config.score(index, u)) continue;
    ++score.updates;
    if (!fix.ok) {
      score.errors.push_back({index, NAN});
      continue;
    }
    ++score.fixed;
    score.left_out += fix.rejected_count > 0 ? 1 : 0;
    offset_sum += fix.offset_m;
    const Eigen::Vector3d error = fix.position - u.truth;
    horizontal.push_back(error.head<2>().norm());
    if (index >= late_from) late.push_back(error.head<2>().norm());
    score.errors.push_back({index, horizontal.back()});
    sigma_z.push_back(std::sqrt(fix.covariance(2, 2)));
    for (int k = 0; k < dims; ++k) {
      covered[k] += std::fabs(error[k]) <= 3.0 * std::sqrt(fix.covariance(k, k)) ? 1 : 0;
    }
  }
  const double n = std::max(1, score.fixed);
  for (double h : horizontal) score.mean_horizontal_m += h / n;
  for (double h : late) score.mean_late_horizontal_m += h / std::max<double>(1.0, static_cast<double>(late.size()));
  score.median_horizontal_m = quantile(horizontal, 0.5);
  score.p95_horizontal_m = quantile(horizontal, 0.95);
  for (int k = 0; k < 3; ++k) score.coverage[k] = covered[k] / n;
  score.mean_offset_m = offset_sum / n;
  score.median_sigma_z_m = quantile(sigma_z, 0.5);
  if (config.learn_anchor_offsets) {
    for (const auto& [id, p] : run.anchors) {
      if (const auto e = learner.estimate(id, run.updates.back().stamp_s)) score.learnt[id] = *e;
    }
  }
  return score;
}

std::string describe(const std::string& label, const Score& s, int dimensions) {
  char line[320];
  std::snprintf(line, sizeof line,
                "%s: horizontal mean %.4f median %.4f p95 %.4f m, fixed %d/%d, left a range out %d, "
                "3-sigma coverage x %.1f %% y %.1f %% z %s (median sigma z %.3f m), mean offset "
                "%+.3f m",
                label.c_str(), s.mean_horizontal_m, s.median_horizontal_m, s.p95_horizontal_m,
                s.fixed, s.updates, s.left_out, 100.0 * s.coverage[0], 100.0 * s.coverage[1],
                dimensions == 3 ? (std::to_string(100.0 * s.coverage[2]).substr(0, 5) + " %").c_str()
                                : "-",
                s.median_sigma_z_m, s.mean_offset_m);
  return line;
}

}  // namespace uwb::real_data
