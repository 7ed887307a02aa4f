// Input and output types of the anchor self-calibration library.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace uwb::calibration {

// One anchor of the deployment, in calibration order: index 0 is the origin, index 1 defines +x,
// the rest lie at +y (3-D: index 2 in the xy-plane at +y, index 3 at +z).
struct AnchorSpec {
  std::uint16_t id = 0;
  std::optional<double> height;            // known mounting height (z when dimensions == 2)
  std::optional<Eigen::Vector3d> position; // known position; required when fixed
  bool fixed = false;                      // position pins the map frame
};

// One inter-anchor range of a round. i->j and j->i may both be present; pairs may be missing.
struct PairRange {
  std::uint16_t from = 0;
  std::uint16_t to = 0;
  double distance_m = 0.0;  // mean of `samples` measurements
  double stddev_m = 0.0;    // standard deviation of those samples; 0 = unknown
  std::uint32_t samples = 1;
};

// A device's range offset carried from an earlier map (its range_offset and variance, grown by
// the time since): the prior of this round's estimate of that device's offset (Options::estimate_bias).
struct CarriedOffset {
  std::uint16_t id = 0;
  double mean_m = 0.0;
  double variance_m2 = 0.0;  // > 0
};

struct AnchorPosition {
  std::uint16_t id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

enum class Method {
  Robust,  // weighted, robust, MDS start, fixed-anchor frames, covariance (the default)
  Paper,   // the TIERS 2020 seed: trilateration from anchors 0 and 1, then plain least squares (Ceres)
};

// Cauchy and Bounded are quadratic inside loss_scale (inliers keep full weight). Beyond it Cauchy
// grows like log(r^2); Bounded tends to a constant (2 a^2 - a^4 / r^2), so a discounted range
// barely pulls at all: outlier rounds are refined with it (see Options::loss).
enum class Loss { Trivial, Huber, Cauchy, GemanMcClure, Bounded };

struct Options {
  Method method = Method::Robust;
  int dimensions = 2;          // 2: planar solve, z = known height (default 0); 3: full 3-D
  bool estimate_bias = false;  // solve a common additive range offset with the positions
  // The range error model of real devices (the deployment's range_model:, fitted to real DWM1001
  // ranges in docs/real_ranges.md; 0 here keeps the purely statistical model of simulations).
  double systematic_sigma_m = 0.0;  // per-pair error that averaging does not remove: a range's
                                    // sigma^2 = (sample SD)^2 / samples + systematic_sigma_m^2
  double offset_sigma_m = 0.0;      // > 0 with estimate_bias: each device's range offset (antenna
                                    // delay) is estimated too, with a prior of this SD about the
                                    // common one; 0: one common bias only

  // Robust method only.
  Loss loss = Loss::Cauchy;    // final loss (Cauchy: quadratic inside loss_scale, Cauchy tail beyond);
                               // a Huber stage runs first when loss != Trivial. Rounds with clear
                               // outliers also try consensus starts, refined with Loss::Bounded,
                               // and keep the solution that explains the most ranges
  bool nlos_one_sided = true;  // robust loss only on ranges longer than the model (NLOS is always
                               // too long); ranges shorter than the model stay quadratic
  double loss_scale = 3.0;     // where the robust loss starts discounting, in units of a range's sigma
  double warm_start_scale = 1.0;  // scale of the Huber stage before the final loss (sigma units):
                                  // small, so NLOS ranges barely pull the start
  double default_sigma_m = 0.05;  // per-sample SD assumed where a range reports stddev 0
  double min_sigma_m = 0.01;      // floor on the sigma of a reported mean (cm quantisation, pair bias)
  double sigma_prior_dof = 4.0;   // reported SDs are shrunk toward their median with this weight
  double max_discounted_fraction = 0.5;  // refuse when the loss discounts more of the ranges
  bool refuse_ambiguous_outliers = true;  // refuse when a range is clearly NLOS but the ranges
                                          // around it have no redundancy to tell which one it is;
                                          // false (the deployment's default): publish the best map
                                          // with the suspects' covariance grown to cover the
                                          // alternative, and a note naming them
  double min_outlier_m = 0.1;             // ... "clearly NLOS": beyond 4/3 loss_scale and this
  double min_redundancy = 0.02;           // redundancy number 1 - leverage below which a pair has
                                          // no check (an outlier there could be swapped for it)
  double min_consensus_gap = 1.0;         // ... or when two solutions with different discounted
                                          // ranges differ in cost by less than this many
                                          // discounted ranges (each costs loss_scale^2 / 2) while
                                          // placing an anchor metres apart

  // Both methods.
  int max_iterations = 50;
  double max_range_m = 1000.0;        // longer ranges are dropped as absurd
  double min_extent_m = 0.3;          // RMS distance of the anchors from their best line (2-D) /
                                      // plane (3-D) below which the geometry is refused
  double max_position_sigma_m = 1.0;  // refuse a map with an anchor less certain than this
  // 3-D anchors too close to one plane (min_extent_m) that all have a known height are solved in
  // the plane instead, each anchor's z its height with this SD (a tape-measured mounting height).
  double near_planar_height_sigma_m = 0.1;
};

struct AnchorEstimate {
  std::uint16_t id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // map frame, metres
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();    // map frame, m^2
  bool is_fixed = false;
  // Metres this device adds to every range it takes part in (its share of the antenna delays):
  // measured range = |p_i - p_j| + range_offset_i + range_offset_j. 0 and 0 = not estimated.
  double range_offset = 0.0;
  double range_offset_variance = 0.0;  // m^2
};

// A pair of anchors whose range(s) the robust loss discounted.
struct DiscountedPair {
  std::uint16_t from = 0;  // the one earlier in calibration order
  std::uint16_t to = 0;
  double residual_m = 0.0; // measured minus fitted (largest of the pair's ranges), after bias
};

// What happened to the input ranges.
struct InputCounts {
  std::size_t received = 0;
  std::size_t used = 0;
  std::size_t dropped_invalid = 0;     // NaN, infinite, <= 0, or longer than max_range_m
  std::size_t dropped_unknown_id = 0;  // from/to not an anchor of the deployment
  std::size_t dropped_self = 0;        // from == to
  std::size_t stddev_ignored = 0;      // NaN/negative stddev, treated as unknown
};

struct Result {
  bool ok = false;
  std::string reason;  // why it was refused (empty when ok)

  std::vector<AnchorEstimate> anchors;  // in calibration order
  // The anchors' joint covariance, map frame, m^2: 3 position coordinates per anchor (x, y, z, in
  // calibration order), then one range offset per anchor; its 3x3 diagonal blocks and the offsets'
  // variances are the anchors' own. Empty when the round was refused.
  Eigen::MatrixXd joint_covariance;
  double residual_rms_m = 0.0;      // RMS of measured - fitted over the ranges the loss kept
  double residual_rms_all_m = 0.0;  // ... over every range used
  bool bias_estimated = false;
  double bias_m = 0.0;              // measured = true distance + bias (+ the devices' own shares,
                                    // AnchorEstimate::range_offset, which include bias / 2 each)
  double bias_stddev_m = 0.0;
  std::vector<DiscountedPair> discounted;
  int iterations = 0;
  bool chirality_from_previous = false;  // the mirror image was chosen to match the previous map
  std::vector<std::uint16_t> offset_steps;  // devices whose carried offset the round contradicted
                                            // (re-powered, swapped): solved without it
  InputCounts input;
  std::vector<std::string> notes;   // things worth logging that did not stop the solve

  explicit operator bool() const { return ok; }
  std::vector<AnchorPosition> positions() const;
};

}  // namespace uwb::calibration
