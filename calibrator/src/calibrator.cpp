#include "uwb/calibration/calibrator.hpp"

#include "calibrator_impl.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace uwb::calibration {

using namespace detail;

std::vector<AnchorPosition> Result::positions() const {
  std::vector<AnchorPosition> out;
  out.reserve(anchors.size());
  for (const auto& a : anchors) out.push_back({a.id, a.position});
  return out;
}

namespace detail {

std::string fmt_m(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g m", v);
  return buf;
}

void to_params(const FrameModel& frame, const Problem& p, const std::vector<Eigen::Vector3d>& positions,
               const Eigen::VectorXd* tail, Eigen::VectorXd& out) {
  const int nt = p.size() - frame.nfree;
  Eigen::VectorXd keep = tail && nt > 0 ? Eigen::VectorXd(tail->tail(nt)) : Eigen::VectorXd::Zero(nt);
  project(frame, positions, out);
  out.conservativeResize(p.size());
  if (nt > 0) out.tail(nt) = keep;
}

}  // namespace detail

// Collinear (2-D) / coplanar (3-D) anchors: the reason, and summary.flat for calibrate()'s retry in
// the plane. Returns false (refused).
bool Calibrator::Impl::refuse_flat(double extent, std::string& reason) {
  const int dims = round.frame.dims;
  reason = std::string("degenerate geometry: the anchors are ") + (dims == 2 ? "collinear" : "coplanar") +
           " (RMS distance from their best " + (dims == 2 ? "line " : "plane ") + fmt_m(extent) +
           ", below min_extent_m " + fmt_m(options.min_extent_m) + ")";
  summary.flat = true;
  return false;
}

namespace {

Result refuse(Result r, std::string reason) {
  r.ok = false;
  r.reason = std::move(reason);
  r.anchors.clear();
  r.discounted.clear();
  r.joint_covariance.resize(0, 0);
  return r;
}

}  // namespace

// One round through the stages (calibrator_impl.hpp); each returns false with the reason to refuse.
Result Calibrator::Impl::run(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                             const std::vector<AnchorPosition>* previous) {
  Result out;
  std::string reason;
  summary.flat = false;
  if (!prepare(anchors, ranges, previous, out, reason)) return refuse(out, reason);
  const Problem p = problem();
  const bool robust = options.method == Method::Robust;
  if (robust ? !robust_solve(anchors, p, out, reason) : !paper_solve(anchors, out, reason))
    return refuse(out, reason);
  if (!normalise_and_check(out, reason)) return refuse(out, reason);
  const LossSpec used_loss = robust ? final_loss() : LossSpec{};
  if (!summarize_residuals(anchors, p, used_loss, out, reason)) return refuse(out, reason);
  if (!covariance(anchors, p, used_loss, reason)) return refuse(out, reason);
  if (!fill_anchors(anchors, out, reason)) return refuse(out, reason);
  if (round.with_bias) report_offsets(p, out);
  grow_for_ambiguity(anchors, out);
  fill_joint_covariance(p, out);
  out.ok = true;
  return out;
}

Calibrator::Calibrator(Options options) : impl_(std::make_unique<Impl>()) { impl_->options = options; }
Calibrator::~Calibrator() = default;
Calibrator::Calibrator(Calibrator&&) noexcept = default;
Calibrator& Calibrator::operator=(Calibrator&&) noexcept = default;

const Options& Calibrator::options() const { return impl_->options; }
void Calibrator::set_options(const Options& options) { impl_->options = options; }

void Calibrator::Impl::index_carried(const std::vector<AnchorSpec>& anchors, const std::vector<CarriedOffset>* carried) {
  round.carried.clear();
  if (!carried || carried->empty()) return;
  round.carried.assign(anchors.size(), CarriedPrior{});
  for (const CarriedOffset& c : *carried)
    for (std::size_t i = 0; i < anchors.size(); ++i)
      if (anchors[i].id == c.id && c.variance_m2 > 0.0 && std::isfinite(c.mean_m) && std::isfinite(c.variance_m2))
        round.carried[i] = CarriedPrior{true, c.mean_m, 1.0 / c.variance_m2};
}

// The devices whose offset in the round alone (`alone`: solved without carried offsets) lies
// beyond 4 sigma of its carried value (sigma^2: the two variances added): the innovation test.
std::vector<std::size_t> Calibrator::Impl::offset_steps(const Result& alone) const {
  std::vector<std::size_t> steps;
  if (!alone.ok || !alone.bias_estimated) return steps;
  for (std::size_t i = 0; i < round.carried.size() && i < alone.anchors.size(); ++i) {
    if (!round.carried[i].known) continue;
    const double var = 1.0 / round.carried[i].inv_var + alone.anchors[i].range_offset_variance;
    if (std::fabs(alone.anchors[i].range_offset - round.carried[i].mean) > 4.0 * std::sqrt(var)) steps.push_back(i);
  }
  return steps;
}

Result Calibrator::Impl::run_carried(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                                     const std::vector<AnchorPosition>* previous,
                                     const std::vector<CarriedOffset>* carried) {
  index_carried(anchors, nullptr);
  if (!carried || carried->empty()) return run(anchors, ranges, previous);
  const Result alone = run(anchors, ranges, previous);
  index_carried(anchors, carried);
  const std::vector<std::size_t> steps = offset_steps(alone);
  std::vector<std::string> notes;
  for (std::size_t i : steps) {
    notes.push_back("device " + std::to_string(anchors[i].id) + ": range offset " + fmt_m(alone.anchors[i].range_offset) +
                    " in this round against " + fmt_m(round.carried[i].mean) +
                    " carried (re-powered or swapped?): solved without the carried value");
    round.carried[i].known = false;
  }
  Result r = run(anchors, ranges, previous);
  for (std::size_t i : steps) r.offset_steps.push_back(anchors[i].id);
  r.notes.insert(r.notes.end(), notes.begin(), notes.end());
  return r;
}

// A 3-D round refused as coplanar is solved again in the plane (near_planar.cpp): each anchor's z
// its height where every anchor's is known, else the anchors' plane itself; the covariance says
// how little the ranges told about z.
Result Calibrator::calibrate(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                             const std::vector<AnchorPosition>* previous, const std::vector<CarriedOffset>* carried) {
  Result r = impl_->run_carried(anchors, ranges, previous, carried);
  if (r.ok || !impl_->summary.flat || impl_->options.dimensions != 3) return r;
  const std::optional<PlaneHeights> heights = plane_heights(anchors, impl_->options);
  if (!heights) {
    r.reason += "; with fixed or surveyed anchors, give every anchor its height for a map in that plane";
    return r;
  }
  const Options three_d = impl_->options;
  impl_->options.dimensions = 2;
  Result planar = impl_->run_carried(heights->specs, ranges, previous, carried);
  impl_->options = three_d;
  if (!planar.ok) {
    r.reason += "; solved in the plane instead: " + planar.reason;
    return r;
  }
  return lift_planar_map(std::move(planar), anchors, *heights, r.reason);
}

Result calibrate(const std::vector<AnchorSpec>& anchors, const std::vector<PairRange>& ranges,
                 const Options& options, const std::vector<AnchorPosition>* previous) {
  Calibrator c(options);
  return c.calibrate(anchors, ranges, previous);
}

}  // namespace uwb::calibration
