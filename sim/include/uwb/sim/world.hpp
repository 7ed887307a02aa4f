// The simulated world: anchors (on robots) and tags that move per step, and the ranging between
// them. Seeded and reproducible: the same config gives the same trajectories and measurements.
// Not thread-safe: one thread drives a World.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "uwb/sim/motion.hpp"
#include "uwb/sim/pair_errors.hpp"
#include "uwb/sim/ranging.hpp"

namespace uwb::sim {

enum class EntityKind { Anchor, Tag };
const char* to_string(EntityKind kind);  // "anchor" | "tag"

struct EntityConfig {
  uint16_t id = 0;                                     // anchor id, or the tag's short address
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // true position at step 0
  MotionSpec motion;
};

struct WorldConfig {
  uint64_t seed = 1;
  double step_s = 1.0;           // simulated time per step, seconds (> 0)
  Box area;                      // everything stays inside; must contain the initial positions
  std::vector<EntityConfig> anchors;  // in calibration order (index = matrix index)
  std::vector<EntityConfig> tags;
  RangingModel anchor_ranging;   // anchor <-> anchor (the TIERS firmware's rounds)
  RangingModel tag_ranging;      // tag <-> anchor (PANS)
};

// One inter-anchor round: pairs(i, j) is anchor i measuring anchor j (i -> j), i, j < size().
struct RangingRound {
  std::vector<uint16_t> anchor_ids;
  uint64_t step = 0;                 // world step the round was measured at
  int measurements_per_pair = 0;
  std::vector<PairStats> pairs;      // row-major size() x size(); the diagonal is invalid

  std::size_t size() const { return anchor_ids.size(); }
  const PairStats& at(std::size_t i, std::size_t j) const { return pairs[i * size() + j]; }
};

struct TagRange {
  std::size_t anchor_index = 0;
  uint16_t anchor_id = 0;
  bool valid = false;     // false: dropout or out of range
  double distance = 0.0;  // metres, when valid
};

class World {
 public:
  // Throws std::invalid_argument with a one-line reason on a bad config.
  explicit World(WorldConfig config);

  // Advances every entity by one step of config().step_s (anchors first, then tags).
  void step();

  uint64_t step_count() const { return step_; }
  double time() const { return static_cast<double>(step_) * config_.step_s; }
  const WorldConfig& config() const { return config_; }

  std::size_t anchor_count() const { return anchors_.size(); }
  std::size_t tag_count() const { return tags_.size(); }
  uint16_t anchor_id(std::size_t i) const { return config_.anchors.at(i).id; }
  uint16_t tag_id(std::size_t i) const { return config_.tags.at(i).id; }
  int anchor_index(uint16_t id) const;  // -1 when absent
  int tag_index(uint16_t id) const;     // -1 when absent
  const Eigen::Vector3d& anchor_position(std::size_t i) const { return anchors_.at(i).position; }
  const Eigen::Vector3d& tag_position(std::size_t i) const { return tags_.at(i).position; }
  const std::vector<Eigen::Vector3d>& anchor_positions() const { return anchor_positions_; }

  double true_anchor_distance(std::size_t i, std::size_t j) const;
  double true_tag_distance(std::size_t tag, std::size_t anchor) const;

  // A round over all anchors, at the current positions (measurements_per_pair >= 1).
  RangingRound anchor_round(int measurements_per_pair);
  // One exchange anchor i -> anchor j (anchor ranging model); nullopt = dropout.
  std::optional<double> anchor_range(std::size_t i, std::size_t j);
  // One update of a tag: a measurement to every anchor, in anchor order.
  std::vector<TagRange> tag_ranges(std::size_t tag);

  // The true per-device offsets of this run (the dwm1001 model; 0 in the simple model): what
  // anchor i adds to every inter-anchor range (anchor ranging model), and what anchor i and tag k
  // add to every tag range (tag ranging model). The site-wide `offset` is not included.
  double anchor_device_offset(std::size_t i) const;
  double anchor_device_offset_in_tag_ranging(std::size_t i) const;
  double tag_device_offset(std::size_t tag) const;
  // The anchor pair's current systematic error and NLOS excess (PairErrors; 0 before its first
  // measurement).
  double anchor_pair_error(std::size_t i, std::size_t j) const;

 private:
  WorldConfig config_;
  std::vector<MotionState> anchors_;
  std::vector<MotionState> tags_;
  std::vector<Eigen::Vector3d> anchor_positions_;
  uint64_t step_ = 0;
  std::size_t anchor_pair(std::size_t i, std::size_t j) const;  // unordered pair slot
  double anchor_link_error(std::size_t i, std::size_t j);       // offsets + pair error now
  // Standard scores of the devices' offsets (one per device and run; see dwm1001.hpp).
  std::vector<double> anchor_z_;
  std::vector<double> tag_z_;
  PairErrors anchor_pairs_;
  PairErrors tag_pairs_;  // slot tag * anchor_count() + anchor
  // Separate streams, so that e.g. how often tags are ranged does not change the trajectories.
  std::mt19937_64 motion_rng_;
  std::mt19937_64 round_rng_;
  std::mt19937_64 tag_rng_;
};

// Derives independent engine seeds from one seed (splitmix64).
uint64_t derive_seed(uint64_t seed, uint64_t stream);

}  // namespace uwb::sim
