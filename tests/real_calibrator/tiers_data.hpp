// The TIERS case-4 recording (tests/data/real/tiers_case4_test1, MIT): 7 static robots, one DW1000
// node each, inter-node ranges and motion-capture truth, read into the calibrator's types.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "simple_fit.hpp"
#include "uwb/calibration/types.hpp"

namespace uwb::real_data {

struct TiersSet {
  std::vector<calibration::AnchorSpec> anchors;     // deploy.yaml's order and heights
  std::map<std::uint16_t, Eigen::Vector3d> truth;   // motion capture, per node id
  std::vector<calibration::PairRange> round;        // round.txt: one published round
  struct Sample {
    double t_s;
    std::uint16_t from, to;
    double range_m;
  };
  std::vector<Sample> samples;                      // samples.txt: every range of the bag
};

// Throws std::runtime_error naming the file on a missing or malformed file.
TiersSet load_tiers(const std::string& dir);

// The samples of [t0, t0 + length) as one round: per unordered pair, the mean, the SD and the
// count of its samples (each measurement appears once as i->j and once as j->i: taken once).
std::vector<calibration::PairRange> window_round(const TiersSet& set, double t0_s, double length_s);

// Plain (unweighted) least squares, with or without one common range bias: the reference fits.
using test::least_squares;

// Mean distance of the map's anchors from the truth after the best 2-D rigid alignment
// (rotation and translation of the map's xy onto the truth's, no mirror image).
double rigid_error_2d(const std::vector<calibration::AnchorEstimate>& map,
                      const std::map<std::uint16_t, Eigen::Vector3d>& truth);

// Largest xy distance between the same anchor in two maps of one frame.
double max_shift_2d(const std::vector<calibration::AnchorEstimate>& a, const std::vector<calibration::AnchorEstimate>& b);

}  // namespace uwb::real_data
