// Replays a recorded run through uwb::localization (solver + per-tag offset tracker) and scores
// the fixes against the truth: horizontal error, share fixed, 3-sigma coverage per axis.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "real_data.hpp"
#include "uwb/localization/anchor_offset_learner.hpp"
#include "uwb/localization/tag_offset_tracker.hpp"

namespace uwb::real_data {

enum class TagOffset {
  kNone,       // b = 0 (the localizer before issue #16)
  kPerUpdate,  // b estimated in every update from N(0, initial_sigma^2), nothing carried over
  kTracked,    // b carried per tag by TagOffsetTracker, solved as the node does (solve_tracked)
  // b carried by the tracker, each update solved with its prior alone: with
  // tracker.first_sigma_m = initial_sigma_m, the localizer before issue #25
  kTrackedPriorOnly,
};

struct ReplayConfig {
  localization::Options options;
  TagOffset offset = TagOffset::kTracked;
  localization::TagOffsetOptions tracker;
  // The anchors' offsets learnt from the fixes (AnchorOffsetLearner), as the node runs it.
  bool learn_anchor_offsets = false;
  localization::AnchorOffsetOptions learner;
  // Which updates the learner learns from and which are scored (index into Run::updates);
  // empty = all. For held-out evaluations: learn on some, score the others.
  std::function<bool(std::size_t, const TagUpdate&)> learn_from;
  std::function<bool(std::size_t, const TagUpdate&)> score;
  // Instead of learning: the anchors' offsets known (an oracle), added to every range's offset.
  std::map<std::uint16_t, double> known_anchor_offsets;
  // A map that changes during the run (as the calibrator refines it): called before each update
  // is solved, it may rewrite the ranges' anchor positions, covariances and offsets; when it
  // returns the new map's offsets, the learner takes that map (as the node does on a new map).
  using MapHook = std::function<std::optional<std::vector<localization::AnchorOffsetLearner::MapAnchor>>(
      std::size_t, const TagUpdate&, std::vector<localization::AnchorRange>&)>;
  MapHook map_for;
  // Every fix as it is made (e.g. to score it in another frame).
  std::function<void(std::size_t, const TagUpdate&, const localization::Fix&)> on_fix;
  // Which updates the mean_last_third_m covers: those from this index on (0: the last third).
  std::size_t late_from = 0;
};

struct Score {
  int updates = 0;
  int fixed = 0;
  int left_out = 0;  // fixes that left at least one range out
  double mean_horizontal_m = 0.0;
  double mean_late_horizontal_m = 0.0;   // over the updates from ReplayConfig::late_from
  double median_horizontal_m = 0.0;
  double p95_horizontal_m = 0.0;
  double coverage[3] = {0.0, 0.0, 0.0};  // share of fixes with |error| <= 3 sigma, per axis
  double mean_offset_m = 0.0;            // mean Fix::offset_m
  double median_sigma_z_m = 0.0;         // 3-D: median of z's standard deviation
  std::map<std::uint16_t, localization::AnchorOffsetLearner::Estimate> learnt;  // at the end
  // Each scored update: its index into Run::updates and its horizontal error (NaN: no fix).
  std::vector<std::pair<std::size_t, double>> errors;
};

Score replay(const Run& run, const ReplayConfig& config);

// One line: "<label>: mean .. median .. p95 .. m, fixed ../.., coverage x .. y .. z .., ...".
std::string describe(const std::string& label, const Score& score, int dimensions);

}  // namespace uwb::real_data
