// Inputs and outputs of one tag fix: the ranges a tag measured to anchors, the solver options and
// the resulting fix. Plain data, no heap: a Fix is returned by value on the hot path.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>

namespace uwb::localization {

// Most anchors one fix takes. More valid ranges than this are refused (FixStatus::kTooManyAnchors)
// so that the solver never allocates: all work arrays are std::array of this size on the stack.
inline constexpr int kMaxAnchors = 32;

// Most ranges one fix leaves out as outliers (see Fix::rejected_count).
inline constexpr int kMaxRejected = 3;

// One measured range from the tag to an anchor of the current anchor map.
struct AnchorRange {
  std::uint16_t anchor_id = 0;                                  // reported back when rejected
  Eigen::Vector3d anchor_position = Eigen::Vector3d::Zero();    // map frame, metres
  Eigen::Matrix3d anchor_covariance = Eigen::Matrix3d::Zero();  // map frame, m^2; zero = exact
  double distance_m = 0.0;
  double stddev_m = 0.0;  // range noise; 0 = unknown, Options::default_range_stddev_m applies
  // The anchor's range offset from the map (metres it adds to every range, e.g. its antenna
  // delay share) and that estimate's variance (m^2): the solver ranges with distance_m -
  // range_offset_m and adds range_offset_variance_m2 to the range's variance. 0/0 = none known.
  double range_offset_m = 0.0;
  double range_offset_variance_m2 = 0.0;
};

// Prior on the tag's own range offset b, common to all of one update's ranges (the tag's antenna
// delay plus whatever the anchors share beyond their map offsets): the model is
// d_i = |p - a_i| + o_i + b + e_i. variance_m2 == 0: b is known to be mean_m (not estimated);
// variance_m2 > 0: b is estimated with the position under the prior N(mean_m, variance_m2);
// variance_m2 == +inf (kFreeOffset): b is free, estimated from the update's ranges alone (they
// need dimensions + 1 of them, and the fix has one degree of freedom fewer: Fix::dof).
struct OffsetPrior {
  double mean_m = 0.0;
  double variance_m2 = 0.0;
};

inline constexpr double kFreeOffset = std::numeric_limits<double>::infinity();

struct Options {
  int dimensions = 3;                    // 3: full 3-D fix; 2: planar fix with z = tag_height
  double tag_height = 0.0;               // metres, map frame; used when dimensions == 2
  double default_range_stddev_m = 0.10;  // for ranges that give stddev_m == 0
  // Per-pair systematic range error that does not average out (range_model.systematic_sigma_m):
  // a range's variance is stddev^2 + systematic_sigma_m^2 (+ its anchor's offset variance). The
  // chi-square test then tolerates ranges biased by a few systematic sigmas and still leaves out
  // NLOS ranges metres long. 0 = ranges err only by their stated stddev.
  double systematic_sigma_m = 0.0;
  // 3-D only: a prior z ~ N(tag_height, height_prior_sigma_m^2) on the tag's height, for anchors
  // nearly in one plane, where a height off that plane lengthens every range by about the same
  // amount and so trades against the tag's range offset (and the horizontal position with it).
  // It counts as one more measurement in the chi-square test. 0 = no prior (z from ranges only).
  double height_prior_sigma_m = 0.0;
  // Outlier test: chi-square test of the normalised residuals at this false-alarm probability;
  // with at least outlier_min_anchors usable ranges, a failing fix is re-solved leaving each
  // anchor out in turn; the best subset is kept when it passes the test or lowers chi-square by
  // more than the 1-dof threshold (Fix::rejected_index says which anchor was left out).
  bool reject_outliers = true;
  int outlier_min_anchors = 5;
  double outlier_false_alarm = 1e-3;
  // Only a range that reads longer than the fix without it predicts may be left out (NLOS and
  // multipath only delay the first path). Halves the rival explanations of a misfit, so fewer
  // outliers are unnameable; off, a range that reads short (e.g. a wrong anchor position) can
  // be left out too.
  bool outliers_long_only = false;
  int max_iterations = 20;      // Gauss-Newton iterations per solve
  double max_range_m = 1000.0;  // ranges above this (or 0, negative, NaN, inf) are dropped: usable_distance()
  // Ambiguity test: the mirror image of the fix across the anchors' best-fit plane (3-D) / line
  // (2-D) is tried too (one cost evaluation gates it; it can only fit when the anchors are close
  // to that plane / line); a distinct consistent minimum there makes the fix ambiguous.
  bool check_mirror = true;
  // What to do when the data admit distinct solutions (mirror image, or an outlier that cannot be
  // named): true = no fix (FixStatus::kAmbiguous); false = a fix with a covariance widened to
  // cover the others (a likelihood-weighted mixture), and Fix::ambiguous set: for a mirror image
  // the better solution, for an unnameable outlier the mixture's mean (its minimum-mean-square
  // estimate; the likeliest member alone is metres off when it is the wrong one).
  bool refuse_ambiguous = true;
};

// The one rule for a measured distance the localizer takes (the node counts the others as
// invalid before it looks the anchor up): finite, above 0, at most max_range_m.
inline bool usable_distance(double distance_m, const Options& options) noexcept {
  return std::isfinite(distance_m) && distance_m > 0.0 && distance_m <= options.max_range_m;
}

enum class FixStatus : std::uint8_t {
  kOk = 0,
  kInvalidOptions,  // Options out of range (see validate_options)
  kTooFewAnchors,   // fewer than 3 usable ranges (3 in 3-D give kUnobservable: a mirror pair),
                    // or fewer than dimensions + 1 with a free offset
  kTooManyAnchors,  // more than kMaxAnchors usable ranges
  kUnobservable,    // geometry leaves a coordinate undetermined (coplanar / collinear anchors)
  kAmbiguous,       // the mirror image fits as well, or an outlier that cannot be named
  kNotConverged,    // Gauss-Newton still moving by more than one standard deviation
};

// Short static English text for a status; never null.
const char* to_string(FixStatus status) noexcept;

struct Fix {
  bool ok = false;
  FixStatus status = FixStatus::kTooFewAnchors;
  const char* reason = "";  // static text, never null: why there is no fix, or a note on it
  Eigen::Vector3d position = Eigen::Vector3d::Zero();    // map frame; z = tag_height in 2-D
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // m^2; 2-D: z row and column are 0
  int anchors_used = 0;                                  // ranges in the final solve
  int ranges_dropped = 0;     // inputs dropped as invalid (NaN, negative, absurd, bad stddev)
  double residual_rms = 0.0;  // metres, RMS of (|p - a_i| - d_i) over the ranges used
  double chi2 = 0.0;          // sum of squared normalised residuals over the ranges used
  int dof = 0;                // anchors_used - dimensions (+ 1 for a height prior, - 1 for a free offset)
  // False when the chi-square test failed and no single anchor could be left out to pass it;
  // the covariance is then scaled by chi2 / dof so that it stays honest.
  bool consistent = true;
  // Only with Options::refuse_ambiguous == false: other solutions fit too, and the covariance is
  // widened to cover them (so it may be far from Gaussian).
  bool ambiguous = false;
  // The range left out as an outlier (the most likely one), as index into the input array.
  std::optional<std::size_t> rejected_index;
  std::optional<std::uint16_t> rejected_anchor_id;  // AnchorRange::anchor_id of it
  // Ranges left out: 1 when the outlier was named; 2..kMaxRejected when several ranges each
  // explained the misfit equally well with distinct positions, so all of them were left out.
  int rejected_count = 0;
  std::array<std::size_t, kMaxRejected> rejected_indices{};
  std::array<std::uint16_t, kMaxRejected> rejected_anchor_ids{};
  int iterations = 0;  // Gauss-Newton iterations of the final solve
  // The tag's range offset b at the fix (OffsetPrior::mean_m when it was not estimated) and its
  // marginal variance (with the prior, the data and the position's uncertainty; 0 when known).
  double offset_m = 0.0;
  double offset_variance_m2 = 0.0;
};

}  // namespace uwb::localization
