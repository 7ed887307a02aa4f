#include "run.hpp"

#include <uwb/calibration/calibrator.hpp>
#include <uwb/calibration/crlb.hpp>
#include <uwb/calibration/map_frame.hpp>
#include <uwb/localization/crlb.hpp>
#include <uwb/localization/localizer.hpp>
#include <uwb/propagation/anchor_propagator.hpp>
#include <uwb/propagation/planar_gauge.hpp>
#include <uwb/propagation/rotation_moments.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>

namespace uwb::study {

namespace cal = uwb::calibration;
namespace loc = uwb::localization;
namespace prop = uwb::propagation;

void Samples::append(const Samples& o) {
  auto cat = [](std::vector<double>& a, const std::vector<double>& b) { a.insert(a.end(), b.begin(), b.end()); };
  cat(anchor_error_m, o.anchor_error_m);
  cat(anchor_sq_all, o.anchor_sq_all);
  cat(anchor_crlb_m2, o.anchor_crlb_m2);
  cat(tag_error_m, o.tag_error_m);
  cat(tag_crlb_m2, o.tag_crlb_m2);
  cat(step_tag_error_m, o.step_tag_error_m);
  cat(step_anchor_error_m, o.step_anchor_error_m);
  calibrations += o.calibrations;
  for (const auto& [why, count] : o.refusal_reasons) refusal_reasons[why] += count;
  failed_calibrations += o.failed_calibrations;
  fixes += o.fixes;
  fix_failures += o.fix_failures;
  simulated_s += o.simulated_s;
}

namespace {

struct MapAnchor {
  Eigen::Vector3d position;
  Eigen::Matrix3d covariance;
};

std::vector<cal::PairRange> to_pair_ranges(const sim::RangingRound& round) {
  std::vector<cal::PairRange> out;
  for (std::size_t i = 0; i < round.size(); ++i)
    for (std::size_t j = 0; j < round.size(); ++j) {
      if (i == j) continue;
      const sim::PairStats& s = round.at(i, j);
      if (!s.valid) continue;
      cal::PairRange r;
      r.from = round.anchor_ids[i];
      r.to = round.anchor_ids[j];
      r.distance_m = s.mean;
      r.stddev_m = s.sd;
      r.samples = s.samples;
      out.push_back(r);
    }
  return out;
}

cal::Options calibrator_options(Case c, Method m, bool estimate_bias) {
  cal::Options o;
  o.dimensions = 2;
  if (m == Method::Paper) {
    o.method = cal::Method::Paper;
    return o;
  }
  o.method = cal::Method::Robust;
  o.estimate_bias = estimate_bias;  // the offsets are unknown: the robust configuration solves them
  if (c == Case::Realistic) {
    // The deployment's range model (docs/real_ranges.md). Rounds whose NLOS pair cannot be named
    // stay refused (the library's default; the deployment's false publishes them with grown
    // covariance). 4 anchors give 6 pairs for 5 unknowns in 2-D: the one redundant range shows
    // that some pair is NLOS but not which, so keeping the previous map is safer than publishing
    // a map bent by that pair.
    o.systematic_sigma_m = 0.07;
    o.offset_sigma_m = 0.06;
  }
  return o;
}

}  // namespace

Samples run_method(Case c, const MethodSpec& spec, std::uint64_t seed, const RunOptions& options) {
  const sim::WorldConfig config = make_world(c, seed);
  sim::World world(config);
  const std::size_t n = world.anchor_count();

  std::vector<cal::AnchorSpec> specs(n);
  for (std::size_t i = 0; i < n; ++i) {
    specs[i].id = world.anchor_id(i);
    specs[i].height = kAnchorHeight;
  }
  cal::Calibrator calibrator(calibrator_options(c, spec.method, options.robust_estimate_bias));

  loc::Options lo;
  lo.dimensions = 2;
  lo.tag_height = kTagHeight;
  lo.default_range_stddev_m = kTagSigma;
  const loc::Localizer localizer(lo);

  prop::PropagatorOptions po;
  po.scale_sigma = options.odometry_scale_error;  // covers the uniform +- scale error (its SD is /sqrt 3)
  po.trigger_sigma_m = spec.method == Method::Odometry ? spec.trigger_sigma_m : 1.0;
  prop::AnchorPropagator propagator(po);

  // Odometry: a shared frame at an unknown heading, per-robot scale errors, white noise.
  std::mt19937_64 odo_rng(sim::derive_seed(seed, 0x0D0));
  const double odo_heading = std::uniform_real_distribution<double>(-M_PI, M_PI)(odo_rng);
  const Eigen::Matrix2d to_odometry = prop::rotation(-odo_heading);
  std::vector<double> odo_scale(n);
  for (auto& s : odo_scale)
    s = 1.0 + std::uniform_real_distribution<double>(-options.odometry_scale_error, options.odometry_scale_error)(odo_rng);
  std::normal_distribution<double> odo_noise(0.0, options.odometry_sigma_m);
  const Eigen::Matrix2d odo_cov = options.odometry_sigma_m * options.odometry_sigma_m * Eigen::Matrix2d::Identity();

  std::vector<cal::RangeSigma> crlb_ranges;
  Samples out;
  std::vector<MapAnchor> map;
  std::vector<cal::AnchorPosition> previous;

  bool refused_last = false;
  bool bias_estimated = false;  // the calibrator drops estimate_bias where the network cannot determine it
  auto calibrate = [&]() {
    const sim::RangingRound round = world.anchor_round(kMeasurementsPerPair);
    const cal::Result r = calibrator.calibrate(specs, to_pair_ranges(round), previous.empty() ? nullptr : &previous);
    refused_last = !r.ok;
    if (!r.ok) {
      ++out.failed_calibrations;
      ++out.refusal_reasons[r.reason];
      return;
    }
    ++out.calibrations;
    bias_estimated = r.bias_estimated;
    previous = r.positions();
    map.assign(n, {});
    std::vector<prop::AnchorState> states(n);
    for (std::size_t i = 0; i < n; ++i) {
      map[i] = {r.anchors[i].position, r.anchors[i].covariance};
      states[i] = {r.anchors[i].id, r.anchors[i].position, r.anchors[i].covariance};
    }
    if (spec.method == Method::Odometry) {
      const std::string why = propagator.on_calibration(states);
      if (!why.empty()) throw std::runtime_error("propagator refused a calibrated map: " + why);
    }
  };

  for (int t = 0; t < options.steps; ++t) {
    if (t > 0) {
      const std::vector<Eigen::Vector3d> before = world.anchor_positions();
      world.step();
      for (std::size_t i = 0; i < n && spec.method == Method::Odometry && propagator.has_map(); ++i) {
        prop::OdometryIncrement inc;
        inc.anchor_id = world.anchor_id(i);
        const Eigen::Vector2d moved = (world.anchor_position(i) - before[i]).head<2>();
        inc.displacement = odo_scale[i] * (to_odometry * moved) + Eigen::Vector2d(odo_noise(odo_rng), odo_noise(odo_rng));
        inc.covariance = odo_cov;
        const std::string why = propagator.on_odometry(inc);
        if (!why.empty()) throw std::runtime_error("propagator refused odometry: " + why);
      }
    }
    bool due = false;
    switch (spec.method) {
      case Method::Paper:
      case Method::Robust:
        due = t % options.period_steps == 0 || (spec.retry_on_refusal && refused_last);
        break;
      case Method::None: due = map.empty(); break;
      case Method::Odometry: due = map.empty() || propagator.recalibration_due(); break;
    }
    if (due) calibrate();
    if (spec.method == Method::Odometry && propagator.has_map()) {
      const auto p = propagator.propagated();
      for (std::size_t i = 0; i < n; ++i) map[i] = {p[i].position, p[i].covariance};
    }

    // Truth in the gauge frame of the anchors' truth at this step.
    const std::vector<Eigen::Vector3d>& true_anchors = world.anchor_positions();
    const auto gauge = prop::planar_gauge(true_anchors);
    if (!gauge) throw std::runtime_error("true anchors degenerate at step " + std::to_string(t));
    const std::vector<Eigen::Vector3d> truth = cal::to_gauge_frame(true_anchors, 2);
    for (std::size_t i = 0; i < n; ++i)
      if ((gauge->apply(true_anchors[i]) - truth[i]).norm() > 1e-6)
        throw std::runtime_error("study gauge disagrees with calibration::to_gauge_frame");

    const bool bias_in_bound = bias_estimated;  // the bound of the model the calibrator solved
    crlb_ranges.clear();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        if (i != j)
          crlb_ranges.push_back({world.anchor_id(i), world.anchor_id(j),
                                 pair_mean_sigma(config, world.true_anchor_distance(i, j))});
    const cal::CrlbResult bound = cal::crlb(specs, true_anchors, crlb_ranges, 2, bias_in_bound);
    if (bound.ok) out.anchor_crlb_m2.push_back(bound.rms_per_anchor_m * bound.rms_per_anchor_m);

    if (map.empty()) {
      out.step_anchor_error_m.push_back(std::numeric_limits<double>::quiet_NaN());
      out.step_tag_error_m.push_back(std::numeric_limits<double>::quiet_NaN());
      out.fix_failures += static_cast<long>(world.tag_count());
      continue;
    }
    double sq_all = 0.0, step_anchor = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double e = (map[i].position - truth[i]).head<2>().norm();
      sq_all += e * e;
      if (i > 0) {
        out.anchor_error_m.push_back(e);
        step_anchor += e;
      }
    }
    out.anchor_sq_all.push_back(sq_all / static_cast<double>(n));
    out.step_anchor_error_m.push_back(step_anchor / static_cast<double>(n - 1));

    double step_tag = 0.0;
    int step_fixes = 0;
    for (std::size_t k = 0; k < world.tag_count(); ++k) {
      const std::vector<sim::TagRange> measured = world.tag_ranges(k);
      std::vector<loc::AnchorRange> ranges, exact;
      for (const sim::TagRange& m : measured) {
        if (!m.valid) continue;
        loc::AnchorRange r;
        r.anchor_id = m.anchor_id;
        r.anchor_position = map[m.anchor_index].position;
        r.anchor_covariance = map[m.anchor_index].covariance;
        r.distance_m = m.distance;
        r.stddev_m = kTagSigma;
        ranges.push_back(r);
        r.anchor_position = truth[m.anchor_index];
        r.anchor_covariance.setZero();
        exact.push_back(r);
      }
      const loc::Fix fix = localizer.solve(ranges);
      if (!fix.ok) {
        ++out.fix_failures;
        continue;
      }
      ++out.fixes;
      const Eigen::Vector3d tag_truth = gauge->apply(world.tag_position(k));
      const double e = (fix.position - tag_truth).head<2>().norm();
      out.tag_error_m.push_back(e);
      step_tag += e;
      ++step_fixes;
      const loc::Crlb tb = loc::crlb(tag_truth, exact, lo);
      if (tb.ok) out.tag_crlb_m2.push_back(tb.trace);
    }
    out.step_tag_error_m.push_back(step_fixes ? step_tag / step_fixes : std::numeric_limits<double>::quiet_NaN());
  }
  out.simulated_s = options.steps * config.step_s;
  return out;
}

}  // namespace uwb::study
