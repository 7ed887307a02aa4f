#include "uwb/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace uwb::sim {

const char* to_string(EntityKind kind) { return kind == EntityKind::Anchor ? "anchor" : "tag"; }

uint64_t derive_seed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

std::string name_of(EntityKind kind, uint16_t id) {
  return std::string(to_string(kind)) + " " + std::to_string(id);
}

void check_entities(const std::vector<EntityConfig>& list, EntityKind kind, const Box& area,
                    std::size_t anchor_count) {
  std::set<uint16_t> ids;
  for (const EntityConfig& e : list) {
    if (!ids.insert(e.id).second) fail("duplicate " + name_of(kind, e.id));
    if (!e.position.allFinite()) fail(name_of(kind, e.id) + ": position must be finite");
    if (kind == EntityKind::Anchor && e.motion.kind == MotionKind::InHull) {
      fail(name_of(kind, e.id) + ": in_hull motion is for tags");
    }
    const std::string why = validate(e.motion, anchor_count);
    if (!why.empty()) fail(name_of(kind, e.id) + ": motion: " + why);
    if (e.motion.kind != MotionKind::InHull && !area.contains(e.position, 1e-6)) {
      fail(name_of(kind, e.id) + ": initial position lies outside the area");
    }
  }
}

// Standard scores, anchors first (adding tags never changes the anchors' offsets).
std::vector<double> draw_scores(std::size_t count, std::mt19937_64& rng) {
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<double> out(count);
  for (double& v : out) v = z(rng);
  return out;
}

}  // namespace

World::World(WorldConfig config)
    : config_(std::move(config)),
      anchor_pairs_(config_.anchor_ranging, config_.anchors.size() * config_.anchors.size(),
                    derive_seed(config_.seed, 4)),
      tag_pairs_(config_.tag_ranging, config_.anchors.size() * config_.tags.size(),
                 derive_seed(config_.seed, 5)) {
  if (!(config_.step_s > 0.0) || !std::isfinite(config_.step_s)) fail("step_s must be > 0");
  if (!config_.area.min.allFinite() || !config_.area.max.allFinite() ||
      (config_.area.max - config_.area.min).minCoeff() < 0.0) {
    fail("area: max must be >= min on every axis");
  }
  if (const std::string why = validate(config_.anchor_ranging); !why.empty()) {
    fail("anchor ranging: " + why);
  }
  if (const std::string why = validate(config_.tag_ranging); !why.empty()) {
    fail("tag ranging: " + why);
  }
  check_entities(config_.anchors, EntityKind::Anchor, config_.area, config_.anchors.size());
  check_entities(config_.tags, EntityKind::Tag, config_.area, config_.anchors.size());

  for (const EntityConfig& a : config_.anchors) {
    anchors_.push_back(initial_state(a.motion, a.position, {}));
    anchor_positions_.push_back(a.position);
  }
  for (const EntityConfig& t : config_.tags) {
    tags_.push_back(initial_state(t.motion, t.position, anchor_positions_));
  }
  motion_rng_.seed(derive_seed(config_.seed, 0));
  round_rng_.seed(derive_seed(config_.seed, 1));
  tag_rng_.seed(derive_seed(config_.seed, 2));
  std::mt19937_64 offset_rng(derive_seed(config_.seed, 3));
  anchor_z_ = draw_scores(anchors_.size(), offset_rng);
  tag_z_ = draw_scores(tags_.size(), offset_rng);
}

void World::step() {
  for (std::size_t i = 0; i < anchors_.size(); ++i) {
    advance(config_.anchors[i].motion, anchors_[i], config_.step_s, config_.area, {}, motion_rng_);
    anchor_positions_[i] = anchors_[i].position;
  }
  for (std::size_t i = 0; i < tags_.size(); ++i) {
    advance(config_.tags[i].motion, tags_[i], config_.step_s, config_.area, anchor_positions_,
            motion_rng_);
  }
  ++step_;
}

int World::anchor_index(uint16_t id) const {
  for (std::size_t i = 0; i < config_.anchors.size(); ++i) {
    if (config_.anchors[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

int World::tag_index(uint16_t id) const {
  for (std::size_t i = 0; i < config_.tags.size(); ++i) {
    if (config_.tags[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

double World::true_anchor_distance(std::size_t i, std::size_t j) const {
  return (anchors_.at(i).position - anchors_.at(j).position).norm();
}

double World::true_tag_distance(std::size_t tag, std::size_t anchor) const {
  return (tags_.at(tag).position - anchors_.at(anchor).position).norm();
}

double World::anchor_device_offset(std::size_t i) const {
  return device_offset(config_.anchor_ranging, anchor_z_.at(i));
}

double World::anchor_device_offset_in_tag_ranging(std::size_t i) const {
  return device_offset(config_.tag_ranging, anchor_z_.at(i));
}

double World::tag_device_offset(std::size_t tag) const {
  return device_offset(config_.tag_ranging, tag_z_.at(tag));
}

std::size_t World::anchor_pair(std::size_t i, std::size_t j) const {
  return std::min(i, j) * anchors_.size() + std::max(i, j);
}

double World::anchor_pair_error(std::size_t i, std::size_t j) const {
  const std::size_t k = anchor_pair(i, j);
  return anchor_pairs_.core(k) + anchor_pairs_.nlos_excess(k);
}

double World::anchor_link_error(std::size_t i, std::size_t j) {
  const std::size_t lo = std::min(i, j), hi = std::max(i, j);
  const Eigen::Vector3d relative = anchors_.at(hi).position - anchors_.at(lo).position;
  return anchor_device_offset(i) + anchor_device_offset(j) +
         anchor_pairs_.measure(anchor_pair(i, j), relative);
}

RangingRound World::anchor_round(int measurements_per_pair) {
  if (measurements_per_pair < 1) throw std::invalid_argument("measurements_per_pair must be >= 1");
  RangingRound r;
  r.step = step_;
  r.measurements_per_pair = measurements_per_pair;
  const std::size_t n = anchors_.size();
  for (std::size_t i = 0; i < n; ++i) r.anchor_ids.push_back(config_.anchors[i].id);
  r.pairs.resize(n * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      r.pairs[i * n + j] = measure_pair(config_.anchor_ranging, true_anchor_distance(i, j),
                                        measurements_per_pair, round_rng_, anchor_link_error(i, j));
    }
  }
  return r;
}

std::optional<double> World::anchor_range(std::size_t i, std::size_t j) {
  return sample_range(config_.anchor_ranging, true_anchor_distance(i, j), round_rng_,
                      anchor_link_error(i, j));
}

std::vector<TagRange> World::tag_ranges(std::size_t tag) {
  std::vector<TagRange> out;
  out.reserve(anchors_.size());
  for (std::size_t a = 0; a < anchors_.size(); ++a) {
    TagRange r;
    r.anchor_index = a;
    r.anchor_id = config_.anchors[a].id;
    const Eigen::Vector3d relative = anchors_[a].position - tags_.at(tag).position;
    const double link = tag_device_offset(tag) + anchor_device_offset_in_tag_ranging(a) +
                        tag_pairs_.measure(tag * anchors_.size() + a, relative);
    if (const auto d = sample_range(config_.tag_ranging, true_tag_distance(tag, a), tag_rng_, link)) {
      r.valid = true;
      r.distance = *d;
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace uwb::sim
