#include "tiers_tags.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

#include "rigid_alignment.hpp"
#include "uwb/localization/shape_covariance.hpp"

namespace uwb::real_data {
namespace {

bool contains(const std::vector<std::uint16_t>& ids, std::uint16_t id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

// Map frame -> mocap frame, fitted on the map's anchors.
test::Rigid2d map_to_truth(const std::vector<calibration::AnchorEstimate>& map,
                           const std::map<std::uint16_t, Eigen::Vector3d>& truth) {
  std::vector<Eigen::Vector2d> m, t;
  for (const auto& a : map) {
    m.push_back(a.position.head<2>());
    t.push_back(truth.at(a.id).head<2>());
  }
  return test::rigid_alignment_2d(m, t);
}

Run map_run(const std::vector<calibration::AnchorEstimate>& map) {
  Run run;
  for (const auto& a : map) {
    run.anchors[a.id] = a.position;
    run.anchor_offsets[a.id] = {a.range_offset, a.range_offset_variance};
  }
  return run;
}

localization::AnchorRange range_to(const calibration::AnchorEstimate& a, double distance_m) {
  localization::AnchorRange r;
  r.anchor_id = a.id;
  r.anchor_position = a.position;
  r.anchor_covariance = a.covariance;
  r.range_offset_m = a.range_offset;
  r.range_offset_variance_m2 = a.range_offset_variance;
  r.distance_m = distance_m;
  return r;
}

// The tag and anchor of a sample between a tag and an anchor of the map (the other way round
// too), or false.
bool tag_sample(const TiersSet::Sample& x, const std::vector<std::uint16_t>& tags,
                const std::map<std::uint16_t, const calibration::AnchorEstimate*>& anchors, std::uint16_t& tag,
                std::uint16_t& anchor) {
  for (const auto& [t, a] : {std::pair{x.from, x.to}, std::pair{x.to, x.from}}) {
    if (contains(tags, t) && anchors.count(a) != 0) {
      tag = t;
      anchor = a;
      return true;
    }
  }
  return false;
}

}  // namespace

TiersSet anchors_only(const TiersSet& set, const std::vector<std::uint16_t>& anchors) {
  TiersSet out;
  for (const auto& a : set.anchors)
    if (contains(anchors, a.id)) out.anchors.push_back(a);
  for (const auto& [id, p] : set.truth)
    if (contains(anchors, id)) out.truth[id] = p;
  for (const auto& x : set.samples)
    if (contains(anchors, x.from) && contains(anchors, x.to)) out.samples.push_back(x);
  if (out.anchors.size() != anchors.size()) throw std::runtime_error("anchors_only: an anchor is not in the set");
  return out;
}

std::string tiers_tags_yaml(const TiersSet& set, const TiersSplit& split, int domain_id) {
  std::string yaml = "domain_id: " + std::to_string(domain_id) + "\nnetwork: net0\nanchors:\n";
  double tag_height = 0.0;
  for (const auto& a : set.anchors) {
    if (contains(split.anchors, a.id))
      yaml += "- id: " + std::to_string(a.id) + "\n  height: " + std::to_string(a.height.value_or(0.0)) + "\n";
    if (contains(split.tags, a.id)) tag_height += a.height.value_or(0.0) / static_cast<double>(split.tags.size());
  }
  return yaml + "localizer:\n  dimensions: 2\n  tag_height: " + std::to_string(tag_height) + "\n";
}

config::Deployment tiers_tags_deployment(const TiersSet& set, const TiersSplit& split) {
  return config::parse_deployment(tiers_tags_yaml(set, split), "tiers_tags.yaml", ".");
}

std::vector<calibration::AnchorEstimate> positions_only(std::vector<calibration::AnchorEstimate> map) {
  for (auto& a : map) {
    a.covariance.setZero();
    a.range_offset = a.range_offset_variance = 0.0;
  }
  return map;
}

std::vector<calibration::AnchorEstimate> as_the_localizer_reads(std::vector<calibration::AnchorEstimate> map) {
  std::vector<localization::MapAnchor> anchors;
  for (const auto& a : map) anchors.push_back({a.position, a.covariance, a.is_fixed});
  if (const auto shape = localization::shape_covariances(anchors))
    for (std::size_t i = 0; i < map.size(); ++i) map[i].covariance = (*shape)[i];
  return map;
}

Run tag_run(const TiersSet& set, const std::vector<calibration::AnchorEstimate>& map, const TiersSplit& split) {
  std::map<std::uint16_t, const calibration::AnchorEstimate*> anchors;
  for (const auto& a : map) anchors[a.id] = &a;
  const test::Rigid2d to_truth = map_to_truth(map, set.truth);
  Run run = map_run(map);
  if (set.samples.empty()) return run;
  std::map<std::uint16_t, std::map<std::uint16_t, double>> latest;  // tag -> anchor -> range
  std::size_t next = 0;
  for (int k = 1;; ++k) {
    const double t = set.samples.front().t_s + k * split.update_period_s;
    if (t > set.samples.back().t_s) break;
    for (; next < set.samples.size() && set.samples[next].t_s <= t; ++next) {
      std::uint16_t tag = 0, anchor = 0;
      if (tag_sample(set.samples[next], split.tags, anchors, tag, anchor))
        latest[tag][anchor] = set.samples[next].range_m;
    }
    for (std::uint16_t tag : split.tags) {
      const auto& heard = latest[tag];
      if (static_cast<int>(heard.size()) < split.min_ranges) continue;
      TagUpdate u;
      u.seq = static_cast<long>(run.updates.size());
      u.tag = tag;
      u.stamp_s = t;
      const Eigen::Vector3d& truth = set.truth.at(tag);
      u.truth << to_truth.rotation.transpose() * (truth.head<2>() - to_truth.translation), truth.z();  // mocap -> map
      for (const auto& [anchor, d] : heard) u.ranges.push_back(range_to(*anchors.at(anchor), d));
      run.updates.push_back(std::move(u));
    }
  }
  return run;
}

}  // namespace uwb::real_data
