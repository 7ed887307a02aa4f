// Refines an anchor map from everything the network hears after it was made: the tags' streamed
// ranges, and later inter-anchor rounds, each fused with what the map already knew.
//
// The map is a Gaussian belief over every anchor's free coordinates and every device's range
// offset (MapBelief: mean and full covariance, so that what a survey or a round leaves correlated
// stays so). Each refine() is one Bayesian update: a joint adjustment (Ceres) of that belief as a
// prior with the measurements gathered since the last update, then the new belief is the
// adjustment's marginal over the anchors. The measurements are used once and dropped, so the cost
// of a second of traffic does not grow with the session's length.
//
// Tag ranges: d = |x_u - p_a| + o_a + b_t + e, x_u the tag's position at update u, o_a the anchor's
// range offset, b_t the tag's own offset (one per tag per refine), e ~ N(0, stddev^2 + sigma_s^2).
// x_u and b_t are nuisance parameters. The anchors' common offset trades against the tags' b_t,
// so tag traffic never moves it; it keeps what the prior (a round, a survey) said.
//
// Per-pair systematic errors (multipath, antenna orientation) stay while a tag stays put, so the
// updates of a standing tag are not independent evidence: an update counts only once its tag has
// moved segment_length_m from its last counted update (MapRefiner::add says whether it counted).
//
// Between updates the belief loosens by a random walk (offsets, and positions of anchors that
// have not moved), so that it keeps learning and never freezes on one session's systematics.
// DDS-free; not thread-safe (the calibrator node serialises calls).
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uwb/calibration/types.hpp"

namespace uwb::calibration {

struct TagRange {
  std::uint16_t anchor = 0;
  double distance_m = 0.0;
  double stddev_m = 0.0;  // 0 = unknown (default_stddev_m)
};

// One tag update: the ranges of one tag at one instant.
struct TagUpdate {
  std::uint16_t tag = 0;
  double stamp_s = 0.0;
  std::vector<TagRange> ranges;
};

struct RefinerOptions {
  int dimensions = 2;              // anchors: 2 = planar (z of each anchor kept), 3 = full 3-D
  int tag_dimensions = 3;          // tags: 2 = z at tag_height, 3 = free (with the height prior)
  double tag_height_m = 0.0;
  double tag_height_sigma_m = 0.0; // 3-D tags: prior N(tag_height, sigma^2) on z; 0 = none
  double systematic_sigma_m = 0.07;  // range_model.systematic_sigma_m
  double default_stddev_m = 0.05;    // per-range SD where a range gives 0
  double unknown_offset_sigma_m = 0.06;  // a device's offset about the common one, where the map
                                         // has none (range_model.offset_sigma_m)
  double common_offset_sigma_m = 0.5;    // ... and the common one's, where the map has none
  double segment_length_m = 0.5;   // see the header comment
  double loss_scale = 3.0;         // Cauchy beyond this many sigmas (NLOS, multipath)
  double position_walk_m_per_sqrt_s = 0.0005;  // anchors that have not moved: 3 cm per hour
  double offset_walk_m_per_sqrt_s = 0.0005;
  std::size_t min_updates = 10;     // refine() with fewer counted updates waits for more
  std::size_t max_updates = 2000;   // window bound: older counted updates are dropped beyond it
  int max_iterations = 25;
};

// nullptr when usable, else a one-line reason.
const char* validate_refiner_options(const RefinerOptions& options) noexcept;

// What one refine() did.
struct Refinement {
  bool ok = false;
  std::string reason;              // why not (too few updates, the solve failed)
  std::size_t updates = 0;         // tag updates the adjustment used
  std::size_t pairs = 0;           // inter-anchor ranges it used
  std::size_t discounted = 0;      // ranges the robust loss discounted (beyond loss_scale)
  double residual_rms_m = 0.0;     // over the ranges it kept
  std::vector<AnchorEstimate> anchors;  // the new map, in the map's order
};

class MapRefiner {
 public:
  explicit MapRefiner(RefinerOptions options = {});
  ~MapRefiner();
  MapRefiner(MapRefiner&&) noexcept;
  MapRefiner& operator=(MapRefiner&&) noexcept;

  const RefinerOptions& options() const;

  // Starts over from a map (a round's, a survey's, the state file's): its positions with their
  // covariance (`joint`, optional: Result::joint_covariance's layout; else each anchor's own) and
  // range offsets. A coordinate with (near) zero variance is held (fixed anchors, the gauge).
  // Anchors in `moving` are held where they are (a robot carries them). Drops the window. A
  // stamp_s of NaN: the random walk starts at the first refine().
  void reset(const std::vector<AnchorEstimate>& map, double stamp_s,
             const Eigen::MatrixXd* joint = nullptr, const std::vector<std::uint16_t>& moving = {});
  bool has_map() const;

  // Takes a tag update for the next refine(); true when it counted (its tag moved far enough, it
  // ranged to at least 3 anchors of the map, and the map fixes it).
  bool add(const TagUpdate& update);
  // Inter-anchor ranges (a round) for the next refine(), with their own sigma model.
  void add_pairs(const std::vector<PairRange>& pairs);
  std::size_t pending_updates() const;
  std::size_t pending_pairs() const;

  // The Bayesian update with what was added since the last one (see the header comment), at
  // stamp_s (the random walk runs from the last one). On failure the map is left as it was, and
  // so is what was added: the next refine() uses it too (the window's bound still applies).
  Refinement refine(double stamp_s);

  // The current belief as a map, in the order of reset()'s map. Its range_offset_variance is each
  // offset's variance about the offsets' mean: what a tag's fix needs (its own offset takes up
  // their common value, which tags never see).
  std::vector<AnchorEstimate> map() const;
  // The belief's covariance in Result::joint_covariance's layout (3 position coordinates per anchor,
  // then one offset per anchor; held coordinates 0). Empty without a map.
  Eigen::MatrixXd joint_covariance() const;
  // The devices' offsets with their whole variance, common value included: the prior of the next
  // round (Calibrator::calibrate's carried offsets). Empty without a map.
  std::vector<CarriedOffset> carried_offsets() const;
  // ... with the offsets' random walk run on to stamp_s (the belief itself is not changed).
  std::vector<CarriedOffset> carried_offsets_at(double stamp_s) const;

  // True when the belief has an anchor beyond 1 sigma from where `published` has it, or a range
  // offset beyond its SD: a refined map worth publishing. The sigma is each anchor's given the
  // others (its block of the information matrix): how well the traffic pins it relative to the
  // rest of the map, not the survey's frame, which the tags never see and which would hide every
  // change of shape. Anchors are matched by position in the lists (the map's order).
  bool moved_beyond_sigma(const std::vector<AnchorEstimate>& published) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uwb::calibration
