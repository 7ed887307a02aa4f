#include "taped_map_session.hpp"

#include <cmath>

namespace uwb::real_data {

std::vector<calibration::AnchorEstimate> taped_map(const Run& run, double error_m, double sigma_m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  std::vector<calibration::AnchorEstimate> map;
  for (const auto& [id, p] : run.anchors) {
    calibration::AnchorEstimate a;
    a.id = id;
    const double t = angle(rng);
    a.position = p + error_m * Eigen::Vector3d(std::cos(t), std::sin(t), 0.0);
    a.covariance = sigma_m * sigma_m * Eigen::Matrix3d::Identity();
    map.push_back(a);
  }
  return map;
}

calibration::RefinerOptions lias_refiner_options() {
  calibration::RefinerOptions o;
  o.dimensions = 2;
  o.tag_dimensions = 3;
  o.tag_height_m = 0.971;
  o.tag_height_sigma_m = 0.3;
  return o;
}

TapedMapSession::TapedMapSession(std::vector<calibration::AnchorEstimate> map,
                                 const calibration::RefinerOptions& options, double refine_period_s,
                                 bool trial)
    : refiner_(options), map_(std::move(map)), period_s_(refine_period_s) {
  if (trial) trial_.emplace(calibration::tag_fix_options(options));
}

ReplayConfig::MapHook TapedMapSession::hook() {
  return [this](std::size_t, const TagUpdate& u, std::vector<localization::AnchorRange>& ranges) {
    return on_update(u, ranges);
  };
}

std::optional<std::vector<localization::AnchorOffsetLearner::MapAnchor>> TapedMapSession::on_update(
    const TagUpdate& u, std::vector<localization::AnchorRange>& ranges) {
  if (last_refine_s_ < 0.0) {
    refiner_.reset(map_, u.stamp_s);
    last_refine_s_ = u.stamp_s;
    history_.push_back({u.stamp_s, map_});
  }
  calibration::TagUpdate in{u.tag, u.stamp_s, {}};
  for (const auto& r : u.ranges) in.ranges.push_back({r.anchor_id, r.distance_m, r.stddev_m});
  refiner_.add(in);
  std::optional<std::vector<calibration::AnchorEstimate>> accepted;
  if (trial_ && trial_->add(in) == calibration::MapTrial::Verdict::kPassed) accepted = trial_->candidate();
  if (u.stamp_s - last_refine_s_ >= period_s_) {
    last_refine_s_ = u.stamp_s;
    const calibration::Refinement r = refiner_.refine(u.stamp_s);
    if (r.ok && refiner_.moved_beyond_sigma(map_)) {
      if (trial_) trial_->propose(r.anchors, map_);
      else accepted = r.anchors;
    }
  }
  std::optional<std::vector<localization::AnchorOffsetLearner::MapAnchor>> changed;
  if (accepted) {
    map_ = *accepted;
    ++published_;
    history_.push_back({u.stamp_s, map_});
    changed.emplace();
    for (const auto& a : map_) changed->push_back({a.id, a.range_offset, a.range_offset_variance});
  }
  use_map(map_, ranges);
  return changed;
}

void use_map(const std::vector<calibration::AnchorEstimate>& map, std::vector<localization::AnchorRange>& ranges) {
  for (auto& r : ranges)
    for (const auto& a : map)
      if (a.id == r.anchor_id) {
        r.anchor_position = a.position;
        r.anchor_covariance = a.covariance;
        r.range_offset_m = a.range_offset;
        r.range_offset_variance_m2 = a.range_offset_variance;
      }
}

ReplayConfig lias_node_config(int dims) {
  ReplayConfig c;
  c.options.dimensions = dims;
  c.options.tag_height = 0.971;
  c.options.height_prior_sigma_m = dims == 3 ? 0.3 : 0.0;
  c.options.systematic_sigma_m = 0.07;
  c.options.refuse_ambiguous = false;
  c.options.outliers_long_only = true;
  c.options.outlier_false_alarm = 0.01;
  c.offset = TagOffset::kTracked;
  c.learn_anchor_offsets = true;
  return c;
}

double mean_anchor_error(const Run& run, const std::vector<calibration::AnchorEstimate>& map) {
  double sum = 0.0;
  for (const auto& a : map) sum += (a.position - run.anchors.at(a.id)).head<2>().norm();
  return map.empty() ? 0.0 : sum / static_cast<double>(map.size());
}

}  // namespace uwb::real_data

namespace uwb::real_data {

double aligned_anchor_error(const Run& run, const std::vector<calibration::AnchorEstimate>& map) {
  std::vector<Eigen::Vector2d> m, t;
  for (const auto& a : map) {
    m.push_back(a.position.head<2>());
    t.push_back(run.anchors.at(a.id).head<2>());
  }
  return test::aligned_error_2d(m, t, false);
}

}  // namespace uwb::real_data

namespace uwb::real_data {

test::Rigid2d survey_frame(const Run& run, const std::vector<calibration::AnchorEstimate>& taped) {
  std::vector<Eigen::Vector2d> truth, map;
  for (const auto& a : taped) {
    truth.push_back(run.anchors.at(a.id).head<2>());
    map.push_back(a.position.head<2>());
  }
  return test::rigid_alignment_2d(truth, map);
}

double frame_error(const Run& run, const std::vector<calibration::AnchorEstimate>& taped) {
  const test::Rigid2d onto_taped = survey_frame(run, taped);
  double sum = 0.0;
  for (const auto& a : taped) {
    const Eigen::Vector2d t = run.anchors.at(a.id).head<2>();
    sum += (onto_taped.apply(t) - t).norm();
  }
  return taped.empty() ? 0.0 : sum / static_cast<double>(taped.size());
}

}  // namespace uwb::real_data
