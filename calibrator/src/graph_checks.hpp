// Combinatorial checks of the range graph before solving.
#pragma once

#include "frame_model.hpp"
#include "measurements.hpp"

#include <string>
#include <vector>

namespace uwb::calibration::detail {

struct GraphStats {
  int unique_pairs = 0;       // unordered pairs with at least one range
  int constraining_pairs = 0; // ... not between two fixed anchors
};

// Refuses (false + reason) a disconnected graph (fixed anchors count as connected to each other),
// fewer constraining pairs than free coordinates, and anchors with fewer partners than free
// coordinates.
bool check_graph(const std::vector<AnchorSpec>& anchors, const FrameModel& frame,
                 const MeasurementSet& set, GraphStats& stats, std::string& reason);

// Whether the rigidity matrix of this graph has full rank (nfree) at a generic (pseudo-random)
// configuration of the frame: if not, the graph itself is flexible whatever the geometry.
bool generically_rigid(const FrameModel& frame, const MeasurementSet& set);

}  // namespace uwb::calibration::detail
