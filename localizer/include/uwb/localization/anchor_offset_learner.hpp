// Learns the anchors' range offsets from the tag fixes themselves, for maps that carry none (e.g.
// surveyed, never calibrated anchors) or carry them with a larger variance than the tags' ranges
// can reach. Every range of a tag to anchor i carries the same offset delta_i, whichever tag
// ranges and wherever it stands; over many fixes (several tags, moving tags) the residuals pin
// delta_i down. DDS-free; not thread-safe (the node serialises calls). Localizer::solve stays
// pure: apply() writes the learnt offsets into the ranges, learn() takes back the fix.
//
// Model of one range of tag t to anchor i (after the map's offset o_i):
//   d_ti = |p_t - a_i| + b_t + delta_i + s_ti + w_ti
// b_t the tag's own offset (free per fix here: see learn()), delta_i the map offset's error,
// s_ti the pair's systematic error (range_model.systematic_sigma_m), constant while the tag stays
// within segment_length_m of where it was (it changes with the pair's geometry), w_ti white noise
// (the range's stddev). delta has the prior N(0, V_i I), V_i = the map's offset variance when
// the map estimated it, else offset_sigma_m^2; and a random walk (process_sigma) over time.
//
// Gauge: a common value added to every delta_i and taken off every b_t changes no range, so the
// data never see the mean of delta (b_t absorbs it). The learner reports deviations: its
// estimate and covariance are projected onto sum_i delta_i = 0 over the map's anchors.
//
// Estimation: a joint linear least squares over delta with each fix's position and b_t
// marginalised out (information form, see learn()), so what a fix absorbs of an offset is not
// mistaken for its absence; per-pair systematic errors are modelled by segments, whose
// information saturates however many fixes they hold.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "uwb/localization/types.hpp"

namespace uwb::localization {

struct AnchorOffsetOptions {
  // Prior SD of an anchor's offset about the anchors' common value (range_model.offset_sigma_m;
  // LIAS 0.062 m, TIERS 0.054 m) where the map has no estimate of it.
  double prior_sigma_m = 0.06;
  // SD of a pair's systematic error (range_model.systematic_sigma_m): the part of a range's error
  // that repeated ranges of one tag at one place share, so their information saturates.
  double systematic_sigma_m = 0.07;
  // A tag that moved this far from where its segment began starts a new, independent segment
  // (the pair errors decorrelate over ~0.5 m of geometry change on DWM1001, sim pair_correlation_m).
  double segment_length_m = 0.5;
  // Random walk of the offsets, m per sqrt(s): antenna delays are device constants that drift
  // with temperature by a few mm; 0.0003 allows 1.8 cm per hour.
  double process_sigma_m_per_sqrt_s = 0.0003;
  // How often (in the fixes' stamps) apply() solves for the offsets again: the solve is O(anchors^3)
  // and offsets change slowly, so at 10 000 fixes/s it runs once a second, not once a fix. 0: every
  // fix. estimate() always solves what has been learnt.
  double refresh_period_s = 1.0;
};

// nullptr when usable, else a static one-line reason.
const char* validate_anchor_offset_options(const AnchorOffsetOptions& options) noexcept;

class AnchorOffsetLearner {
 public:
  // One anchor of the map in use: its id and the map's range offset (and that one's variance,
  // 0 = not estimated).
  struct MapAnchor {
    std::uint16_t id = 0;
    double range_offset_m = 0.0;
    double range_offset_variance_m2 = 0.0;
  };
  struct Estimate {
    double offset_m = 0.0;     // learnt correction, added to the map's range offset
    double variance_m2 = 0.0;  // its posterior variance (a deviation from the anchors' mean)
  };

  explicit AnchorOffsetLearner(const AnchorOffsetOptions& options = AnchorOffsetOptions{});

  const AnchorOffsetOptions& options() const noexcept { return options_; }

  // The map in use; positions may change (moving anchors, a refined map). When the anchors are
  // the same but their offsets or variances differ (a new calibration estimated them), what was
  // learnt is carried over: re-expressed about the new offsets, with the new map's variances as
  // its prior (see rebase()). Everything learnt is dropped only when the anchor set changes.
  // Returns true when something learnt was dropped.
  bool set_map(const std::vector<MapAnchor>& anchors);

  // Adds the learnt offset to range_offset_m of every range to an anchor that has been learnt
  // from, and sets range_offset_variance_m2 to the learnt posterior variance (the map's own
  // variance entered as the prior, so the posterior already combines the two).
  void apply(AnchorRange* ranges, std::size_t count, double stamp_s);
  void apply(std::vector<AnchorRange>& ranges, double stamp_s) {
    apply(ranges.data(), ranges.size(), stamp_s);
  }

  // Learns from a fix of `tag` solved from `ranges` (as passed to the solver, after apply()) with
  // `options`. Returns false (nothing learnt) unless the fix is ok, consistent, unambiguous, left
  // no range out, used every range, at least dimensions + 2 of them, all to anchors of the map.
  bool learn(std::uint16_t tag, double stamp_s, const AnchorRange* ranges, std::size_t count,
             const Fix& fix, const Options& options);
  bool learn(std::uint16_t tag, double stamp_s, const std::vector<AnchorRange>& ranges,
             const Fix& fix, const Options& options) {
    return learn(tag, stamp_s, ranges.data(), ranges.size(), fix, options);
  }

  // The current estimate of an anchor (nullopt: not in the map, or nothing learnt yet).
  std::optional<Estimate> estimate(std::uint16_t anchor, double stamp_s);
  std::uint64_t fixes_learnt() const noexcept { return fixes_learnt_; }

 private:
  // Accumulated information of one tag's current segment (see learn()), over the slots it ranged.
  struct Segment {
    Eigen::Vector3d start = Eigen::Vector3d::Zero();
    int fixes = 0;
    double systematic_share = 0.0;  // sum over fixes of the mean systematic share of variance
    std::vector<int> slots;         // the state's slots this segment touched (local index -> slot)
    Eigen::MatrixXd information;    // sum of the fixes' Lambda_t, over `slots`
    Eigen::VectorXd vector;         // sum of the fixes' eta_t, over `slots`
  };

  void reset();
  bool rebase(const std::vector<MapAnchor>& anchors);
  double prior_information(const MapAnchor& anchor) const;
  int local_index(Segment& segment, int slot);
  void add_scaled(const Segment& segment, double sign, Eigen::MatrixXd& info, Eigen::VectorXd& vec) const;
  void close_segment(Segment& segment);
  void grow_closed(double stamp_s);
  void refresh(double stamp_s);

  AnchorOffsetOptions options_;
  std::vector<MapAnchor> map_;
  std::map<std::uint16_t, int> slot_;  // anchor id -> index into the state
  // Prior and closed segments in information form (Lambda, eta) at closed_stamp_s_; the open
  // segments' information kept summed beside it, so a fix costs O(its ranges^2), not O(tags).
  Eigen::MatrixXd closed_information_;
  Eigen::VectorXd closed_vector_;
  double closed_stamp_s_ = 0.0;
  bool closed_stamp_set_ = false;
  std::map<std::uint16_t, Segment> open_;  // per tag
  Eigen::MatrixXd open_information_;       // sum over open_ of each segment's scaled information
  Eigen::VectorXd open_vector_;
  std::vector<bool> seen_;                 // per slot: some learnt fix ranged to it
  // The estimate (deviations), refreshed lazily.
  bool dirty_ = true;
  bool refreshed_ = false;
  double refreshed_s_ = 0.0;
  Eigen::VectorXd mean_;
  Eigen::VectorXd variance_;
  std::uint64_t fixes_learnt_ = 0;
};

}  // namespace uwb::localization
