// The calibrator's internals. One round goes through named stages, each a member of Impl that
// works in its own workspace:
//
//   prepare   (round_preparation.cpp)  options, anchors, frame, clean ranges, sigmas, graph
//                                      checks, the bias decision, the previous map by index
//   start     (robust_search.cpp)      the previous map, else classical MDS
//   search    (robust_search.cpp)      least squares -> Huber -> final loss, a retry from MDS,
//                                      escapes of stuck anchors, consensus starts (the previous
//                                      map one of them), rival maps
//             (suspect_places.cpp)     other places for the anchors with clear outliers
//   paper     (round_preparation.cpp)  Method::Paper: trilateration and plain least squares
//   summary   (map_summary.cpp)        symmetries and the geometry check, residuals, covariance,
//                                      the anchors' estimates and range offsets
//   ambiguity (ambiguity.cpp)          outliers suspected but not located: refuse, or publish with
//                                      the suspects' covariance grown
//
// run() (calibrator.cpp) calls them in that order and reads in one screen.
#pragma once

#include "uwb/calibration/calibrator.hpp"

#include "dense_solver.hpp"
#include "frame_model.hpp"
#include "graph_checks.hpp"
#include "initial_guess.hpp"
#include "measurements.hpp"
#include "relocalization.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace uwb::calibration {

struct Calibrator::Impl {
  Options options;

  // prepare: the round as the solver sees it.
  struct Round {
    detail::FrameModel frame;
    detail::MeasurementSet set;
    detail::GraphStats stats;
    std::vector<std::optional<Eigen::Vector3d>> prev;  // the previous map by anchor index; empty: none
    bool prev_complete = false;                        // ... and it has every anchor
    bool with_bias = false;
    std::vector<detail::CarriedPrior> carried;  // by anchor index; empty: none (see calibrate())
    const std::vector<std::optional<Eigen::Vector3d>>* previous() const { return prev.empty() ? nullptr : &prev; }
  } round;

  // start and search: scratch of the robust solve.
  struct Search {
    detail::MdsWorkspace mds;
    detail::SolverWorkspace solver;
    detail::RelocalizationWorkspace relo;
    std::vector<int> suspects, suspect_count;
    std::vector<Eigen::Vector3d> start_points, positions, rival_positions;  // start_points: a solver start
    std::vector<std::vector<Eigen::Vector3d>> start_sets;  // consensus starts, best first
    std::vector<Eigen::VectorXd> starts;
    std::vector<std::pair<double, Eigen::VectorXd>> candidates;  // (consensus cost, solution)
    Eigen::VectorXd x_alt, x_start, x_cons, x_mds;
    std::vector<double> res, lev, sig;
  } search;

  // summary: the solution and what the stages after the solve derive from it.
  struct Summary {
    Eigen::VectorXd x;                        // free coordinates, then bias and devices' offsets
    std::vector<Eigen::Vector3d> positions;  // map frame
    Eigen::MatrixXd cov;                     // over x
    std::size_t kept = 0;                    // ranges the loss kept
    double ss_white = 0.0;                   // their whitened sum of squares
    bool flat = false;                       // refused: collinear (2-D) / coplanar (3-D)
  } summary;

  // ambiguity: an outlier suspected but not located.
  struct Ambiguity {
    std::string why;                      // empty: none
    std::vector<Eigen::Matrix3d> growth;  // per anchor: what its covariance grows by
  } ambiguity;

  Result run(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
             const std::vector<AnchorPosition>* previous);
  // run() with carried offsets (Calibrator::calibrate's contract, in the options' dimensions).
  Result run_carried(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                     const std::vector<AnchorPosition>* previous, const std::vector<CarriedOffset>* carried);
  // Carried offsets (calibrate()): the round is solved alone first; a device whose carried offset
  // it contradicts (offset_steps) is dropped from them, and the round solved with the rest.
  void index_carried(const std::vector<AnchorSpec>& anchors, const std::vector<CarriedOffset>* carried);
  std::vector<std::size_t> offset_steps(const Result& alone) const;

  // prepare
  bool prepare(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
               const std::vector<AnchorPosition>* previous, Result& out, std::string& reason);
  void decide_bias(Result& out);
  void index_previous(const std::vector<AnchorSpec>& anchors, const std::vector<AnchorPosition>* previous,
                      Result& out);
  detail::Problem problem() const;
  bool paper_solve(const std::vector<AnchorSpec>& anchors, Result& out, std::string& reason);

  // start and search
  detail::LossSpec final_loss() const;
  bool start(const std::vector<AnchorSpec>& anchors, const detail::Problem& p, bool& from_previous,
             std::string& reason);
  bool start_from_mds(const std::vector<AnchorSpec>& anchors, const detail::Problem& p, Eigen::VectorXd& out,
                      std::string& reason);
  double solve_stages(const detail::Problem& p, Eigen::VectorXd& xv, int& iterations, bool& singular);
  bool robust_solve(const std::vector<AnchorSpec>& anchors, const detail::Problem& p, Result& out,
                    std::string& reason);
  bool search_outliers(const std::vector<AnchorSpec>& anchors, const detail::Problem& p, Result& out,
                       std::string& reason);
  void refine_consensus_start(const std::vector<AnchorSpec>& anchors, const detail::Problem& p, Result& out);
  double choose_by_consensus(const std::vector<AnchorSpec>& anchors, const detail::Problem& p, double tol,
                             Result& out);
  // Each suspect anchor at other places its ranges give, the map refined from each (suspect_places.cpp).
  double try_suspect_places(const std::vector<AnchorSpec>& anchors, const detail::Problem& p, double tol,
                            double best, Result& out);
  // The anchors with a clear outlier at xv, most outliers first, into search.suspects.
  void collect_suspects(const detail::Problem& p, const detail::LossSpec& loss, const Eigen::VectorXd& xv);
  // by_consensus: a move is kept when it lowers the consensus cost, else the robust cost.
  void escape_local_minima(const std::vector<AnchorSpec>& anchors, const detail::Problem& p,
                           const detail::LossSpec& loss, Eigen::VectorXd& xv, int& iterations, bool by_consensus);
  std::string rival_map(const std::vector<AnchorSpec>& anchors, const detail::Problem& p,
                        const detail::LossSpec& loss, const Eigen::VectorXd& best_x, double best_cost,
                        double min_shift_m);
  double discounted_fraction(const detail::Problem& p, const detail::LossSpec& loss, const Eigen::VectorXd& xv);
  bool clear_outlier(const detail::LossSpec& loss, std::size_t k) const;
  bool any_clear_outlier(const detail::Problem& p, const detail::LossSpec& loss, const Eigen::VectorXd& xv);
  double consensus_tolerance();

  // summary
  bool normalise_and_check(Result& out, std::string& reason);
  bool refuse_flat(double extent, std::string& reason);
  bool summarize_residuals(const std::vector<AnchorSpec>& anchors, const detail::Problem& p,
                           const detail::LossSpec& used_loss, Result& out, std::string& reason);
  bool covariance(const std::vector<AnchorSpec>& anchors, const detail::Problem& p,
                  const detail::LossSpec& used_loss, std::string& reason);
  bool fill_anchors(const std::vector<AnchorSpec>& anchors, Result& out, std::string& reason);
  void report_offsets(const detail::Problem& p, Result& out) const;
  void fill_joint_covariance(const detail::Problem& p, Result& out) const;

  // ambiguity
  std::string ambiguous_outlier(const std::vector<AnchorSpec>& anchors, const detail::Problem& p,
                                const detail::LossSpec& loss, const Eigen::VectorXd& xv, const Eigen::MatrixXd& hinv);
  // Records an ambiguity (its growth already added), or returns true: refuse instead.
  bool note_ambiguity(const std::string& why);
  void grow_anchor(std::size_t i, double radius_m);
  void grow_for_ambiguity(const std::vector<AnchorSpec>& anchors, Result& out) const;
};

namespace detail {

std::string fmt_m(double v);

// The parameter vector of `positions` (projected onto the frame's free coordinates), with the
// range-offset part (bias, devices' offsets) copied from `tail` or zero.
void to_params(const FrameModel& frame, const Problem& p, const std::vector<Eigen::Vector3d>& positions,
               const Eigen::VectorXd* tail, Eigen::VectorXd& out);

// Near-coplanar anchors in 3-D (near_planar.cpp): the anchors as the planar solve takes them, and
// the SD of each one's z.
struct PlaneHeights {
  std::vector<AnchorSpec> specs;
  double sigma_m = 0.0;
  bool from_heights = false;  // every anchor's height given; else z is the anchors' plane
};
std::optional<PlaneHeights> plane_heights(const std::vector<AnchorSpec>& anchors, const Options& options);
Result lift_planar_map(Result planar, const std::vector<AnchorSpec>& anchors, const PlaneHeights& heights,
                       const std::string& why_not_3d);

}  // namespace detail
}  // namespace uwb::calibration
