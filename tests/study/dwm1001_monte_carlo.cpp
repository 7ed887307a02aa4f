#include "dwm1001_monte_carlo.hpp"

#include "rigid_alignment.hpp"
#include "simple_fit.hpp"

#include <uwb/calibration/calibrator.hpp>
#include <uwb/sim/dwm1001.hpp>
#include <uwb/sim/world.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace uwb::study::testing {

namespace cal = uwb::calibration;

namespace {

// N anchors around an ellipse with jitter (3..7 m from the centre), 0.3 m high, standing still:
// the corrected dwm1001 model (as the bridge's range_offset leaves the TIERS rounds).
sim::WorldConfig network(int anchors, std::uint64_t seed) {
  std::mt19937_64 rng(sim::derive_seed(seed, 0x1A7));
  std::uniform_real_distribution<double> jitter(-0.25, 0.25), radius(3.0, 7.0);
  sim::WorldConfig w;
  w.seed = seed;
  w.area.min = Eigen::Vector3d(-20, -20, 0);
  w.area.max = Eigen::Vector3d(20, 20, 2);
  for (int k = 0; k < anchors; ++k) {
    const double a = 2.0 * M_PI * k / anchors + jitter(rng), r = radius(rng);
    sim::EntityConfig e;
    e.id = static_cast<std::uint16_t>(k + 1);
    e.position = Eigen::Vector3d(r * std::cos(a), 0.8 * r * std::sin(a), 0.3);
    w.anchors.push_back(e);
  }
  w.anchor_ranging = sim::dwm1001_tiers_corrected_model();
  return w;
}

// The round as the calibrator takes it; `oracle`: minus the devices' true offsets.
std::vector<cal::PairRange> ranges_of(const sim::World& world, const sim::RangingRound& round, bool oracle) {
  std::vector<cal::PairRange> out;
  for (std::size_t i = 0; i < round.size(); ++i)
    for (std::size_t j = 0; j < round.size(); ++j) {
      const sim::PairStats& s = round.at(i, j);
      if (i == j || !s.valid) continue;
      const double known = oracle ? world.anchor_device_offset(i) + world.anchor_device_offset(j) : 0.0;
      out.push_back({round.anchor_ids[i], round.anchor_ids[j], s.mean - known, s.sd, s.samples});
    }
  return out;
}

cal::Options options(bool estimate_bias, double offset_sigma_m) {
  cal::Options o;
  o.dimensions = 2;
  o.estimate_bias = estimate_bias;
  o.systematic_sigma_m = 0.07;
  o.offset_sigma_m = offset_sigma_m;
  o.refuse_ambiguous_outliers = false;
  return o;
}

// The round's mean anchor error, or NaN when it was refused.
double solve(Way& way, const std::vector<cal::AnchorSpec>& specs, const std::vector<cal::PairRange>& ranges,
             const cal::Options& o, const std::vector<Eigen::Vector2d>& truth) {
  ++way.rounds;
  const cal::Result r = cal::calibrate(specs, ranges, o);
  if (!r.ok) return std::nan("");
  std::vector<Eigen::Vector2d> map;
  for (const cal::AnchorEstimate& a : r.anchors) map.push_back(a.position.head<2>());
  const double e = uwb::test::aligned_error_2d(map, truth, true);  // the mirror image is the gauge's choice
  way.mean_error_m += e;
  ++way.answered;
  return e;
}

void compare(AgainstSimple& c, double product, double simple) {
  if (std::isnan(product) || std::isnan(simple)) return;
  ++c.compared;
  if (product <= simple) return;
  ++c.worse;
  if (product > simple + 0.01) ++c.worse_by_1cm;
  c.mean_excess_m += product - simple;
  c.max_excess_m = std::max(c.max_excess_m, product - simple);
}

}  // namespace

MonteCarlo dwm1001_monte_carlo(int anchors, int runs, int samples, std::uint64_t seed) {
  MonteCarlo mc;
  for (int run = 0; run < runs; ++run) {
    sim::World world(network(anchors, sim::derive_seed(seed, static_cast<std::uint64_t>(run))));
    std::vector<cal::AnchorSpec> specs;
    std::vector<Eigen::Vector2d> truth;
    for (std::size_t i = 0; i < world.anchor_count(); ++i) {
      specs.push_back({world.anchor_id(i), 0.3, std::nullopt, false});
      truth.push_back(world.anchor_position(i).head<2>());
    }
    const sim::RangingRound round = world.anchor_round(samples);
    const std::vector<cal::PairRange> measured = ranges_of(world, round, false);
    const double product = solve(mc.estimated, specs, measured, options(true, 0.06), truth);
    compare(mc.against_simple, product, solve(mc.simple, specs, measured, uwb::test::least_squares(true), truth));
    solve(mc.oracle, specs, ranges_of(world, round, true), options(false, 0.0), truth);
    solve(mc.common, specs, measured, options(true, 0.0), truth);
    solve(mc.no_offsets, specs, measured, options(false, 0.0), truth);
  }
  for (Way* w : {&mc.estimated, &mc.oracle, &mc.common, &mc.no_offsets, &mc.simple})
    if (w->answered) w->mean_error_m /= static_cast<double>(w->answered);
  if (mc.against_simple.worse) mc.against_simple.mean_excess_m /= static_cast<double>(mc.against_simple.worse);
  return mc;
}

}  // namespace uwb::study::testing
