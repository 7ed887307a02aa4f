// A recorded tag run with truth, as stored in tests/data/real/<run>/: map.txt (id x y z),
// tags.txt (seq tag anchor distance_m stddev_m; one seq = one tag update), tags_truth.txt
// (seq tag x y z) and epochs.txt (seq tag t_s).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "uwb/localization/types.hpp"

namespace uwb::real_data {

struct TagUpdate {
  long seq = 0;
  std::uint16_t tag = 0;
  double stamp_s = 0.0;
  Eigen::Vector3d truth = Eigen::Vector3d::Zero();
  std::vector<localization::AnchorRange> ranges;  // anchor positions from the map filled in
};

struct Run {
  std::map<std::uint16_t, Eigen::Vector3d> anchors;
  // The map's range offset of each anchor and its variance (m, m^2), as the calibrator publishes
  // them; an anchor not in here has none (0/0, e.g. a surveyed map).
  struct Offset {
    double m = 0.0;
    double variance_m2 = 0.0;
  };
  std::map<std::uint16_t, Offset> anchor_offsets;
  std::vector<TagUpdate> updates;  // in seq order
};

// Throws std::runtime_error naming the file and line when something is missing or malformed.
Run load_run(const std::string& folder);

}  // namespace uwb::real_data
