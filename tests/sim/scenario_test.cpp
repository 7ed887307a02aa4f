// The sim: section: what it builds, and one-line errors naming the key.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "uwb/sim/dwm1001.hpp"
#include "uwb/sim/fault.hpp"
#include "uwb/sim/scenario.hpp"

namespace uwb::sim {
namespace {

const char* kBase = R"(
anchors:
  - id: 1
  - id: 2
  - id: 3
    position: [8.0, 6.0, 0.3]
  - id: 4
devices:
  - {port: dev/a1, protocol: tiers-autocal, role: anchor, id: 1}
  - {port: dev/t1, protocol: pans-shell, role: tag, id: 0x1A01}
sim:
  seed: 11
  step_s: 0.25
  steps: 40
  ground_truth: out/truth.csv
  anchors:
    - {id: 1, position: [0, 0, 0.3], motion: {model: paper, velocity: [0.1, 0, 0], noise: 0.02}}
    - {id: 2, position: [8, 0, 0.3], motion: random_walk}
    - {id: 4, position: [0, 6, 0.3]}
  tags:
    - {id: 0x1A01, position: [2, 2, 1.0], motion: {model: in_hull}}
    - {id: 7, position: [1, 1, 0.5]}
  ranging:
    anchors: {sigma: 0.03, offset: 0.3574, nlos_probability: 0.05}
  tiers: {pair_timeout_s: 0.05}
  pans: {max_anchors: 0, anchor_positions: configured}
  faults:
    - {at_s: 3, port: dev/t1, kind: vanish, duration_s: 1.5}
    - {at_step: 4, port: dev/a1, kind: garbage, count: 10}
)";

// As load_deployment("/base/test.yaml") would give it.
Scenario parse(const std::string& text) {
  config::Deployment d = config::parse_deployment(text, "/base/test.yaml", "/base");
  d.file = "/base/test.yaml";
  return scenario_from_deployment(std::move(d));
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

// kBase with the first occurrence of `from` replaced by `to`.
std::string edit(const std::string& from, const std::string& to) {
  std::string s = kBase;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(Scenario, BuildsTheWorldFromTheSection) {
  const Scenario s = parse(kBase);
  EXPECT_EQ(s.world.seed, 11u);
  EXPECT_DOUBLE_EQ(s.world.step_s, 0.25);
  EXPECT_EQ(s.steps, 40u);
  EXPECT_EQ(s.ground_truth, std::filesystem::path("/base/out/truth.csv"));
  ASSERT_EQ(s.world.anchors.size(), 4u);
  EXPECT_EQ(s.world.anchors[0].motion.kind, MotionKind::Paper);
  EXPECT_EQ(s.world.anchors[0].motion.velocity, Eigen::Vector3d(0.1, 0, 0));
  EXPECT_DOUBLE_EQ(s.world.anchors[0].motion.noise, 0.02);
  EXPECT_DOUBLE_EQ(s.world.anchors[0].motion.max_step, 0.1);
  EXPECT_EQ(s.world.anchors[1].motion.kind, MotionKind::RandomWalk);
  EXPECT_EQ(s.world.anchors[2].position, Eigen::Vector3d(8, 6, 0.3));  // from anchors[].position
  EXPECT_EQ(s.world.anchors[2].motion.kind, MotionKind::Static);
  ASSERT_EQ(s.world.tags.size(), 2u);
  EXPECT_EQ(s.world.tags[0].id, 0x1A01);
  // in_hull from a position: weights that reproduce it.
  EXPECT_NEAR((s.world.tags[0].position - Eigen::Vector3d(2, 2, 1.0)).norm(), 0.0, 1e-9);
  EXPECT_EQ(s.world.tags[0].motion.weights.size(), 4u);
  EXPECT_DOUBLE_EQ(s.world.anchor_ranging.offset, 0.3574);
  EXPECT_DOUBLE_EQ(s.world.anchor_ranging.sigma, 0.03);
  EXPECT_DOUBLE_EQ(s.world.tag_ranging.quantum, 0.001);  // PANS default: millimetres
  EXPECT_EQ(s.tiers.measurements_per_pair, 5);          // calibrator.measurements_per_pair
  EXPECT_DOUBLE_EQ(s.tiers.pair_timeout_s, 0.05);
  EXPECT_EQ(s.pans.max_anchors, 0u);
  EXPECT_EQ(s.pans.anchor_positions, KnownAnchorPositions::Configured);
  ASSERT_EQ(s.faults.size(), 2u);
  EXPECT_EQ(s.faults[0].kind, FaultKind::Garbage);  // sorted by time: step 4 = 1 s
  EXPECT_DOUBLE_EQ(s.faults[0].at_s, 1.0);
  EXPECT_EQ(s.faults[0].port, "/base/dev/a1");
  EXPECT_EQ(s.faults[1].kind, FaultKind::Vanish);
  EXPECT_DOUBLE_EQ(s.faults[1].duration_s, 1.5);
  // The area defaults to the positions' box, grown.
  EXPECT_TRUE(s.world.area.contains(Eigen::Vector3d(-4, -4, 0)));
}

TEST(Scenario, ErrorsAreOneLineNamingTheKey) {
  struct Case {
    std::string text, expect;
  };
  const Case cases[] = {
      {edit("sigma: 0.03", "sigmaa: 0.03"), "/base/test.yaml: sim.ranging.anchors.sigmaa: unknown key"},
      {edit("sigma: 0.03", "sigma: -1"), "/base/test.yaml: sim.ranging.anchors.sigma: must be in"},
      {edit("    - {id: 4, position: [0, 6, 0.3]}\n", ""), "/base/test.yaml: sim.anchors: anchor 4 has no true position"},
      {edit("{id: 0x1A01, position: [2, 2, 1.0], motion: {model: in_hull}}", "{id: 0x1A02, position: [2, 2, 1]}"),
       "/base/test.yaml: devices[1].id: tag 0x1A01 has no sim.tags entry"},
      {edit("protocol: tiers-autocal, role: anchor, id: 1", "protocol: tiers-autocal, role: tag, id: 7"),
       "/base/test.yaml: devices[0].role: a tiers-autocal device is an anchor"},
      {edit("port: dev/t1, kind: vanish", "port: dev/nope, kind: vanish"), "/base/test.yaml: sim.faults[0].port: no device has port /base/dev/nope"},
      {edit("kind: vanish", "kind: explode"), "/base/test.yaml: sim.faults[0].kind: unknown fault 'explode'"},
      {edit("steps: 40", "steps: 40\n  duration_s: 5"), "/base/test.yaml: sim.duration_s: give steps or duration_s, not both"},
      {edit("motion: random_walk", "motion: teleport"), "/base/test.yaml: sim.anchors[1].motion: unknown motion model 'teleport'"},
      {edit("{id: 0x1A01, position: [2, 2, 1.0]", "{id: 0x1A01, position: [20, 2, 1.0]"),
       "/base/test.yaml: sim.tags[0].position: not inside the anchors' hull"},
      {edit("step_s: 0.25", "step_s: fast"), "/base/test.yaml: sim.step_s: expected a number, got 'fast'"},
      {edit("step_s: 0.25", "step_s: 0"), "/base/test.yaml: sim.step_s: must be in 0.001..3600 seconds, got 0"},
      {edit("{id: 7, position: [1, 1, 0.5]}", "{id: 7, position: [100, 1, 0.5]}\n  area: {min: [-1, -1, 0], max: [10, 10, 2]}"),
       "/base/test.yaml: sim: tag 7: initial position lies outside the area"},
      {edit("anchor_positions: configured", "anchor_positions: guessed"), "/base/test.yaml: sim.pans.anchor_positions: unknown value 'guessed'"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.text);
    EXPECT_EQ(e.rfind(c.expect, 0), 0u) << "got: " << e << "\nwanted: " << c.expect;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

TEST(Scenario, TheDwm1001ModelIsAPresetTheKeysOverride) {
  const Scenario s = parse(edit("anchors: {sigma: 0.03, offset: 0.3574, nlos_probability: 0.05}",
                                "anchors: {model: dwm1001, pair_sigma: 0.05, device_offset_mean: 0.2}\n"
                                "    tags: {model: dwm1001, pair_correlation_m: 2, pair_far_nlos_fraction: 0}"));
  const RangingModel preset = dwm1001_tiers_model();
  const RangingModel& a = s.world.anchor_ranging;
  EXPECT_DOUBLE_EQ(a.pair_sigma, 0.05);
  EXPECT_DOUBLE_EQ(a.device_offset_mean, 0.2);
  EXPECT_DOUBLE_EQ(a.device_offset_sd, preset.device_offset_sd);
  EXPECT_DOUBLE_EQ(a.pair_nlos_fraction, preset.pair_nlos_fraction);
  EXPECT_DOUBLE_EQ(a.sigma, preset.sigma);
  EXPECT_DOUBLE_EQ(a.quantum, 0.01);
  const RangingModel& t = s.world.tag_ranging;
  EXPECT_DOUBLE_EQ(t.device_offset_mean, dwm1001_pans_model().device_offset_mean);
  EXPECT_DOUBLE_EQ(t.pair_correlation_m, 2.0);
  EXPECT_DOUBLE_EQ(t.pair_far_nlos_fraction, 0.0);
  EXPECT_DOUBLE_EQ(t.quantum, 0.001);
  // The new keys work without the preset; the simple model keeps them at 0.
  const Scenario plain = parse(kBase);
  EXPECT_FALSE(plain.world.anchor_ranging.has_pair_errors());
  EXPECT_DOUBLE_EQ(plain.world.anchor_ranging.device_offset_sd, 0.0);
  struct Case {
    std::string from, to, expect;
  };
  const Case bad[] = {
      {"nlos_probability: 0.05}", "model: dwm1000}", "/base/test.yaml: sim.ranging.anchors.model: unknown ranging model 'dwm1000'"},
      {"nlos_probability: 0.05}", "pair_sigmaa: 0.1}", "/base/test.yaml: sim.ranging.anchors.pair_sigmaa: unknown key"},
      {"nlos_probability: 0.05}", "pair_sigma: -0.1}", "/base/test.yaml: sim.ranging.anchors.pair_sigma: must be in"},
      {"nlos_probability: 0.05}", "pair_nlos_fraction: 0.7, pair_far_nlos_fraction: 0.5}",
       "/base/test.yaml: sim.ranging.anchors: pair_nlos_fraction + pair_far_nlos_fraction must be <= 1"},
      {"nlos_probability: 0.05}", "pair_nlos_min: 0.8}", "/base/test.yaml: sim.ranging.anchors: pair_nlos_max must be >= pair_nlos_min"},
  };
  for (const Case& c : bad) {
    const std::string e = error_of(edit(c.from, c.to));
    EXPECT_EQ(e.rfind(c.expect, 0), 0u) << "got: " << e << "\nwanted: " << c.expect;
  }
}

TEST(Scenario, WithoutASimSectionNeedsKnownPositions) {
  const std::string no_sim = "anchors:\n  - {id: 1, position: [0,0,0]}\n  - {id: 2, position: [5,0,0]}\n  - {id: 3, position: [0,5,0]}\n";
  const Scenario s = parse(no_sim);
  EXPECT_EQ(s.world.anchors.size(), 3u);
  EXPECT_EQ(s.steps, 0u);
  EXPECT_TRUE(s.ground_truth.empty());
  EXPECT_NE(error_of("anchors:\n  - {id: 1}\n  - {id: 2}\n  - {id: 3}\n").find("anchor 1 has no true position"), std::string::npos);
}

TEST(Scenario, TheDemoDeploymentLoads) {
  const Scenario s = load_scenario(UWB_DEMO_YAML);
  EXPECT_EQ(s.world.anchors.size(), 4u);
  EXPECT_EQ(s.world.tags.size(), 3u);
  EXPECT_EQ(s.deployment.devices.size(), 7u);
  EXPECT_DOUBLE_EQ(s.world.step_s, 0.5);
  EXPECT_EQ(s.steps, 60u);
  // The calibrator recalibrates every 10 steps.
  EXPECT_DOUBLE_EQ(s.deployment.calibrator.period_s, 10 * s.world.step_s);
  for (const auto& a : s.world.anchors) {
    EXPECT_LE(a.motion.max_step, 0.1);
    EXPECT_EQ(a.motion.kind, MotionKind::Paper);
  }
  // Real DWM1001 ranges (the dwm1001 model): the tiers devices' constant correction removes the
  // raw antenna delays but for a common remainder of a few cm a pair and the devices' spread.
  const RangingModel& ar = s.world.anchor_ranging;
  for (const auto& d : s.deployment.devices) {
    if (d.protocol == config::Protocol::TiersAutocal) {
      EXPECT_LT(std::abs(d.range_offset + ar.offset + 2.0 * ar.device_offset_mean), 0.05);
    }
    EXPECT_EQ(d.port.rfind(s.deployment.run_dir + "/", 0), 0u) << d.port;  // $run_dir/anchor1 ...
  }
  EXPECT_EQ(s.ground_truth.string(), s.deployment.run_dir + "/ground_truth.csv");
  EXPECT_NEAR(ar.device_offset_sd, 0.055, 0.01);
  EXPECT_NEAR(ar.pair_sigma, 0.07, 0.01);
  EXPECT_GT(ar.pair_nlos_fraction, 0.0);
  EXPECT_GE(ar.sigma, 0.02);
  EXPECT_LE(ar.sigma, 0.03);
  EXPECT_DOUBLE_EQ(ar.quantum, 0.01);
  EXPECT_GT(s.world.tag_ranging.pair_sigma, 0.0);
  // A round fits well inside a recalibration period.
  EXPECT_LT(s.tiers.round_seconds(4), 1.5);
  // Everything moves: anchors drift by at most 0.1 m per step, tags follow inside the hull.
  World w(s.world);
  const std::vector<Eigen::Vector3d> a0 = w.anchor_positions();
  const Eigen::Vector3d t0 = w.tag_position(0);
  for (uint64_t k = 0; k < s.steps; ++k) {
    const std::vector<Eigen::Vector3d> before = w.anchor_positions();
    w.step();
    for (std::size_t i = 0; i < w.anchor_count(); ++i) {
      EXPECT_LE((w.anchor_position(i) - before[i]).cwiseAbs().maxCoeff(), 0.1 + 1e-12);
    }
  }
  for (std::size_t i = 0; i < w.anchor_count(); ++i) EXPECT_GT((w.anchor_position(i) - a0[i]).norm(), 1.0);
  EXPECT_GT((w.tag_position(0) - t0).norm(), 0.5);
}

TEST(Scenario, ParsingLeavesTheDocumentAlone) {
  const Scenario s = parse(kBase);
  const YAML::Node m = s.deployment.root["sim"]["anchors"][0]["motion"];
  ASSERT_TRUE(m.IsMap());
  EXPECT_EQ(m["model"].as<std::string>(), "paper");
}

TEST(FaultCommand, Parses) {
  Fault f = parse_fault_command("vanish /tmp/x/tag1 2.5");
  EXPECT_EQ(f.kind, FaultKind::Vanish);
  EXPECT_EQ(f.port, "/tmp/x/tag1");
  EXPECT_DOUBLE_EQ(f.duration_s, 2.5);
  f = parse_fault_command("garbage tag1");
  EXPECT_EQ(f.count, 32);
  f = parse_fault_command("  truncate tag1 3 ");
  EXPECT_EQ(f.count, 3);
  f = parse_fault_command("hang tag1");
  EXPECT_DOUBLE_EQ(f.duration_s, 2.0);
  EXPECT_THROW(parse_fault_command("explode tag1"), std::invalid_argument);
  EXPECT_THROW(parse_fault_command("vanish"), std::invalid_argument);
  EXPECT_THROW(parse_fault_command("garbage tag1 lots"), std::invalid_argument);
  EXPECT_THROW(parse_fault_command("garbage tag1 1.5"), std::invalid_argument);
  EXPECT_THROW(parse_fault_command("hang tag1 0"), std::invalid_argument);
  EXPECT_THROW(parse_fault_command("hang tag1 1 2"), std::invalid_argument);
  EXPECT_THROW(parse_fault_command(""), std::invalid_argument);
}

}  // namespace
}  // namespace uwb::sim
