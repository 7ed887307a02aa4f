// Starts for the solver: one position per anchor (a point set; MDS calls it a configuration), in
// an arbitrary frame (align_to_frame moves them into the map frame).
#pragma once

#include "measurements.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace uwb::calibration::detail {

// Working memory reused between calls.
struct MdsWorkspace {
  Eigen::MatrixXd dist, weight, gram;
};

// Classical MDS on the distance matrix (mean of each pair's ranges; in 2-D reduced to horizontal
// distances with the known heights; missing pairs completed by shortest paths; distances between
// fixed anchors without ranges taken from their positions). dims columns; z = 0 in 2-D.
// `weakest_extent` is sqrt(lambda_dims / N): the RMS spread along the weakest axis.
bool mds_start(const std::vector<AnchorSpec>& anchors, int dims, const MeasurementSet& set,
                       MdsWorkspace& ws, std::vector<Eigen::Vector3d>& points,
                       double& weakest_extent, std::string& reason);

// NLOS-proof starts: grown anchor by anchor from up to max_bases base triangles (3-D: tetrahedra),
// each anchor placed where most of its ranges to the placed anchors agree (within tolerance_m).
// `bias` is subtracted from every range first. One point set per base that could be grown,
// the one with the most consistent pairs first; false when none could.
bool consensus_starts(const std::vector<AnchorSpec>& anchors, int dims, const MeasurementSet& set,
                              double bias, double tolerance_m, int max_bases,
                              std::vector<std::vector<Eigen::Vector3d>>& sets);

// The paper's start: anchor 0 at the origin, anchor 1 at (d01, 0), every other anchor from its
// distances to anchors 0 and 1 in the +y half-plane (clamped to the x-axis when the triangle
// inequality fails). 3-D: z from the anchors' heights relative to anchor 0 (0 when unknown).
bool paper_start(const std::vector<AnchorSpec>& anchors, int dims, const MeasurementSet& set,
                         std::vector<Eigen::Vector3d>& points, std::string& reason);

}  // namespace uwb::calibration::detail
