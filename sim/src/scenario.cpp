#include "uwb/sim/scenario.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <utility>

#include "uwb/sim/dwm1001.hpp"
#include "uwb/config/yaml_reader.hpp"

namespace uwb::sim {

namespace fs = std::filesystem;
using config::Bounds;
using config::YamlReader;

namespace {

std::string hex_id(uint16_t id) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04X", static_cast<unsigned>(id));
  return buf;
}

// `model: dwm1001` starts from the fitted preset of the link (anchors: the TIERS firmware's raw
// rounds; tags: PANS; see dwm1001.hpp), `model: simple` (the default) from `m`; the other keys
// then override single parameters.
RangingModel ranging_preset(const YamlReader& r, const YAML::Node& n, const std::string& key,
                            bool anchors, RangingModel m) {
  if (!n["model"]) return m;
  const std::string name = r.string(n["model"], key + ".model");
  if (name == "simple") return m;
  if (name == "dwm1001") return anchors ? dwm1001_tiers_model() : dwm1001_pans_model();
  r.fail(key + ".model", "unknown ranging model '" + name + "' (expected simple or dwm1001)");
}

void read_pair_keys(const YamlReader& r, const YAML::Node& n, const std::string& key, RangingModel& m) {
  auto num = [&](const char* k, double& v, double lo, double hi) {
    if (n[k]) v = r.number(n[k], key + "." + k, Bounds::in(lo, hi));
  };
  num("device_offset_mean", m.device_offset_mean, -10.0, 10.0);
  num("device_offset_sd", m.device_offset_sd, 0.0, 10.0);
  num("pair_sigma", m.pair_sigma, 0.0, 10.0);
  num("pair_correlation_m", m.pair_correlation_m, 1e-6, 1e6);
  num("pair_nlos_fraction", m.pair_nlos_fraction, 0.0, 1.0);
  num("pair_nlos_min", m.pair_nlos_min, 1e-6, 100.0);
  num("pair_nlos_max", m.pair_nlos_max, 1e-6, 100.0);
  num("pair_far_nlos_fraction", m.pair_far_nlos_fraction, 0.0, 1.0);
  num("pair_far_nlos_min", m.pair_far_nlos_min, 1e-6, 100.0);
  num("pair_far_nlos_max", m.pair_far_nlos_max, 1e-6, 100.0);
}

RangingModel read_ranging(const YamlReader& r, const YAML::Node& n, const std::string& key,
                          bool anchors, RangingModel m) {
  if (!n) return m;
  r.require_map(n, key, {"model", "sigma", "sigma_per_m", "offset", "bias_per_m", "quantum", "nlos_probability",
                       "nlos_min", "nlos_max", "dropout_probability", "max_range", "device_offset_mean",
                       "device_offset_sd", "pair_sigma", "pair_correlation_m", "pair_nlos_fraction",
                       "pair_nlos_min", "pair_nlos_max", "pair_far_nlos_fraction", "pair_far_nlos_min",
                       "pair_far_nlos_max"});
  m = ranging_preset(r, n, key, anchors, m);
  if (n["sigma"]) m.sigma = r.number(n["sigma"], key + ".sigma", Bounds::in(0.0, 10.0));
  if (n["sigma_per_m"]) m.sigma_per_m = r.number(n["sigma_per_m"], key + ".sigma_per_m", Bounds::in(0.0, 1.0));
  if (n["offset"]) m.offset = r.number(n["offset"], key + ".offset", Bounds::in(-10.0, 10.0));
  if (n["bias_per_m"]) m.bias_per_m = r.number(n["bias_per_m"], key + ".bias_per_m", Bounds::in(-0.5, 0.5));
  if (n["quantum"]) m.quantum = r.number(n["quantum"], key + ".quantum", Bounds::in(0.0, 1.0));
  if (n["nlos_probability"]) m.nlos_probability = r.number(n["nlos_probability"], key + ".nlos_probability", Bounds::in(0.0, 1.0));
  if (n["nlos_min"]) m.nlos_min = r.number(n["nlos_min"], key + ".nlos_min", Bounds::in(1e-6, 100.0));
  if (n["nlos_max"]) m.nlos_max = r.number(n["nlos_max"], key + ".nlos_max", Bounds::in(1e-6, 100.0));
  if (n["dropout_probability"]) m.dropout_probability = r.number(n["dropout_probability"], key + ".dropout_probability", Bounds::in(0.0, 1.0));
  if (n["max_range"]) m.max_range = r.number(n["max_range"], key + ".max_range", Bounds::in(0.0, 10000.0));
  read_pair_keys(r, n, key, m);
  if (const std::string why = validate(m); !why.empty()) r.fail(key, why);
  return m;
}

MotionSpec read_motion(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  MotionSpec m;
  if (!n) return m;
  if (n.IsMap()) {
    r.check_keys(n, key, {"model", "velocity", "noise", "max_step", "weights"});
    if (!n["model"]) r.fail(key + ".model", "missing (static, paper, random_walk or in_hull)");
  } else if (!n.IsScalar()) {
    r.fail(key, "expected a model name or a mapping {model: ..., ...}");
  }
  // (Never assign to a YAML::Node here: assignment writes through into the document.)
  const std::string name = n.IsMap() ? r.string(n["model"], key + ".model") : r.string(n, key);
  const auto kind = motion_kind_from_string(name);
  if (!kind) r.fail(key, "unknown motion model '" + name + "' (expected static, paper, random_walk or in_hull)");
  m.kind = *kind;
  if (n.IsMap()) {
    if (n["velocity"]) m.velocity = r.vec3(n["velocity"], key + ".velocity");
    if (n["noise"]) m.noise = r.number(n["noise"], key + ".noise", Bounds::in(0.0, 100.0));
    if (n["max_step"]) m.max_step = r.number(n["max_step"], key + ".max_step", Bounds::in(0.0, 100.0));
    if (n["weights"]) m.weights = r.numbers(n["weights"], key + ".weights");
  }
  return m;
}

struct SimEntity {
  uint16_t id = 0;
  std::optional<Eigen::Vector3d> position;
  MotionSpec motion;
  std::string key;
};

std::vector<SimEntity> read_entities(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  std::vector<SimEntity> out;
  if (!n) return out;
  r.require_list(n, key);
  std::set<uint16_t> ids;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    const YAML::Node e = n[i];
    r.require_map(e, k, {"id", "position", "motion"});
    if (!e["id"]) r.fail(k + ".id", "missing");
    SimEntity s;
    s.key = k;
    s.id = static_cast<uint16_t>(r.integer(e["id"], k + ".id", 0, 65535));
    if (!ids.insert(s.id).second) r.fail(k + ".id", "duplicate id " + std::to_string(s.id));
    if (e["position"]) s.position = r.vec3(e["position"], k + ".position");
    s.motion = read_motion(r, e["motion"], k + ".motion");
    out.push_back(std::move(s));
  }
  return out;
}

fs::path resolve(const fs::path& base, const std::string& p) {
  const fs::path path(p);
  return (path.is_absolute() ? path : base / path).lexically_normal();
}

Box default_area(const WorldConfig& w) {
  Box b;
  b.min = Eigen::Vector3d::Constant(1e300);
  b.max = Eigen::Vector3d::Constant(-1e300);
  auto include = [&](const Eigen::Vector3d& p) {
    b.min = b.min.cwiseMin(p);
    b.max = b.max.cwiseMax(p);
  };
  for (const EntityConfig& a : w.anchors) include(a.position);
  for (const EntityConfig& t : w.tags) include(t.position);
  b.min -= Eigen::Vector3d(5.0, 5.0, 0.5);
  b.max += Eigen::Vector3d(5.0, 5.0, 0.5);
  return b;
}

}  // namespace

Scenario scenario_from_deployment(config::Deployment deployment) {
  Scenario s;
  s.deployment = std::move(deployment);
  const config::Deployment& d = s.deployment;
  const std::string file = d.file.empty() ? std::string("(deployment)") : d.file.string();
  const fs::path base = d.file.empty() ? fs::current_path() : d.file.parent_path();
  const YamlReader r(file, base);

  const YAML::Node& root = d.root;
  const YAML::Node sim = root["sim"];
  if (sim) {
    r.require_map(sim, "sim", {"seed", "step_s", "steps", "duration_s", "ground_truth", "area", "anchors",
                             "tags", "ranging", "tiers", "pans", "faults"});
  }
  const YAML::Node no_sim(YAML::NodeType::Map);
  auto key = [&](const char* k) { return sim ? sim[k] : no_sim[k]; };  // missing keys stay undefined

  WorldConfig& w = s.world;
  if (key("seed")) w.seed = static_cast<uint64_t>(r.integer(key("seed"), "sim.seed", 0, 0x7FFFFFFFFFFFFFFFL));
  if (key("step_s")) w.step_s = r.number(key("step_s"), "sim.step_s", Bounds::in(0.001, 3600.0, "seconds"));
  if (key("steps")) s.steps = static_cast<uint64_t>(r.integer(key("steps"), "sim.steps", 0, 1000000000L));
  if (key("duration_s")) s.duration_s = r.number(key("duration_s"), "sim.duration_s", Bounds::in(0.0, 1e9, "seconds"));
  if (s.steps > 0 && s.duration_s > 0.0) r.fail("sim.duration_s", "give steps or duration_s, not both");
  if (key("ground_truth")) {
    const std::string p = r.string(key("ground_truth"), "sim.ground_truth");
    if (p.empty()) r.fail("sim.ground_truth", "expected a path, got an empty string");
    s.ground_truth = resolve(base, p);
  }

  // Anchors: the deployment's, in its order; true positions from sim.anchors or anchors[].position.
  const std::vector<SimEntity> sim_anchors = read_entities(r, key("anchors"), "sim.anchors");
  for (const SimEntity& e : sim_anchors) {
    if (d.anchor_index(e.id) < 0) r.fail(e.key + ".id", "anchor " + std::to_string(e.id) + " is not in anchors:");
  }
  for (const config::AnchorConfig& a : d.anchors) {
    EntityConfig ec;
    ec.id = a.id;
    const auto it = std::find_if(sim_anchors.begin(), sim_anchors.end(),
                                 [&](const SimEntity& e) { return e.id == a.id; });
    if (it != sim_anchors.end() && it->position) ec.position = *it->position;
    else if (a.position) ec.position = *a.position;
    else r.fail("sim.anchors", "anchor " + std::to_string(a.id) +
                               " has no true position (give sim.anchors[].position or anchors[].position)");
    if (it != sim_anchors.end()) {
      if (it->motion.kind == MotionKind::InHull) r.fail(it->key + ".motion", "in_hull is for tags");
      ec.motion = it->motion;
    }
    w.anchors.push_back(ec);
  }
  std::vector<Eigen::Vector3d> initial;
  for (const EntityConfig& a : w.anchors) initial.push_back(a.position);

  for (const SimEntity& e : read_entities(r, key("tags"), "sim.tags")) {
    EntityConfig ec;
    ec.id = e.id;
    ec.motion = e.motion;
    if (e.motion.kind == MotionKind::InHull) {
      double z = 0.0;
      for (const auto& p : initial) z += p.z() / static_cast<double>(initial.size());
      if (e.position) z = e.position->z();
      if (ec.motion.weights.empty()) {
        if (e.position) {
          const auto wts = hull_weights(initial, *e.position);
          if (!wts) r.fail(e.key + ".position", "not inside the anchors' hull (give motion.weights instead)");
          ec.motion.weights = *wts;
        } else {
          ec.motion.weights.assign(initial.size(), 1.0);
        }
      }
      if (const std::string why = validate(ec.motion, initial.size()); !why.empty()) r.fail(e.key + ".motion", why);
      ec.position = initial_state(ec.motion, Eigen::Vector3d(0, 0, z), initial).position;
    } else {
      if (!e.position) r.fail(e.key + ".position", "missing (the tag's true position)");
      ec.position = *e.position;
    }
    w.tags.push_back(ec);
  }

  if (const YAML::Node area = key("area")) {
    r.require_map(area, "sim.area", {"min", "max"});
    if (!area["min"] || !area["max"]) r.fail("sim.area", "needs min: [x, y, z] and max: [x, y, z]");
    w.area.min = r.vec3(area["min"], "sim.area.min");
    w.area.max = r.vec3(area["max"], "sim.area.max");
    if ((w.area.max - w.area.min).minCoeff() < 0.0) r.fail("sim.area", "max must be >= min on every axis");
  } else {
    w.area = default_area(w);
  }

  RangingModel tag_default;
  tag_default.sigma = 0.05;
  tag_default.quantum = 0.001;  // PANS reports millimetres
  w.anchor_ranging = RangingModel{};
  w.tag_ranging = tag_default;
  if (const YAML::Node ranging = key("ranging")) {
    r.require_map(ranging, "sim.ranging", {"anchors", "tags"});
    w.anchor_ranging = read_ranging(r, ranging["anchors"], "sim.ranging.anchors", true, w.anchor_ranging);
    w.tag_ranging = read_ranging(r, ranging["tags"], "sim.ranging.tags", false, w.tag_ranging);
  }

  s.tiers.measurements_per_pair = d.calibrator.measurements_per_pair;
  if (const YAML::Node t = key("tiers")) {
    r.require_map(t, "sim.tiers", {"measurements_per_pair", "pair_timeout_s", "measurement_interval_s"});
    if (t["measurements_per_pair"])
      s.tiers.measurements_per_pair = static_cast<int>(r.integer(t["measurements_per_pair"], "sim.tiers.measurements_per_pair", 1, 1000));
    if (t["pair_timeout_s"]) s.tiers.pair_timeout_s = r.number(t["pair_timeout_s"], "sim.tiers.pair_timeout_s", Bounds::in(0.0, 60.0, "seconds"));
    if (t["measurement_interval_s"])
      s.tiers.measurement_interval_s = r.number(t["measurement_interval_s"], "sim.tiers.measurement_interval_s", Bounds::in(0.0, 10.0, "seconds"));
  }

  if (const YAML::Node p = key("pans")) {
    r.require_map(p, "sim.pans", {"max_anchors", "anchor_positions", "stream_period_s"});
    if (p["max_anchors"]) s.pans.max_anchors = static_cast<std::size_t>(r.integer(p["max_anchors"], "sim.pans.max_anchors", 0, 255));
    if (p["anchor_positions"]) {
      const std::string v = r.string(p["anchor_positions"], "sim.pans.anchor_positions");
      const auto k = known_anchor_positions_from_string(v);
      if (!k) r.fail("sim.pans.anchor_positions", "unknown value '" + v + "' (expected initial, true or configured)");
      s.pans.anchor_positions = *k;
    }
    if (p["stream_period_s"]) s.pans.stream_period_s = r.number(p["stream_period_s"], "sim.pans.stream_period_s", Bounds::in(0.01, 60.0, "seconds"));
  }

  // Devices must map onto the world.
  std::set<std::pair<int, uint16_t>> seen;
  for (std::size_t i = 0; i < d.devices.size(); ++i) {
    const config::DeviceConfig& dev = d.devices[i];
    const std::string k = "devices[" + std::to_string(i) + "]";
    if (dev.protocol == config::Protocol::TiersAutocal && dev.role != config::Role::Anchor) {
      r.fail(k + ".role", "a tiers-autocal device is an anchor");
    }
    if (dev.role == config::Role::Tag && std::none_of(w.tags.begin(), w.tags.end(), [&](const EntityConfig& t) { return t.id == dev.id; })) {
      r.fail(k + ".id", "tag " + hex_id(dev.id) + " has no sim.tags entry (its true position)");
    }
    if (!seen.insert({static_cast<int>(dev.role), dev.id}).second) {
      r.fail(k + ".id", std::string("a second device for ") + config::to_string(dev.role) + " " + std::to_string(dev.id));
    }
  }

  if (const YAML::Node faults = key("faults")) {
    r.require_list(faults, "sim.faults");
    for (std::size_t i = 0; i < faults.size(); ++i) {
      const std::string k = "sim.faults[" + std::to_string(i) + "]";
      const YAML::Node f = faults[i];
      r.require_map(f, k, {"kind", "port", "at_s", "at_step", "duration_s", "count"});
      if (!f["kind"]) r.fail(k + ".kind", "missing (garbage, truncate, vanish, stuck_tlv or hang)");
      const std::string kind_name = r.string(f["kind"], k + ".kind");
      const auto kind = fault_kind_from_string(kind_name);
      if (!kind) r.fail(k + ".kind", "unknown fault '" + kind_name + "' (expected garbage, truncate, vanish, stuck_tlv or hang)");
      if (!f["port"]) r.fail(k + ".port", "missing (the device's port path)");
      const std::string port = resolve(base, r.string(f["port"], k + ".port")).string();
      if (std::none_of(d.devices.begin(), d.devices.end(), [&](const config::DeviceConfig& dev) { return dev.port == port; })) {
        r.fail(k + ".port", "no device has port " + port);
      }
      std::optional<double> amount;
      if (f["duration_s"]) amount = r.number(f["duration_s"], k + ".duration_s", Bounds::in(0.0, 1e9, "seconds"));
      if (f["count"]) amount = static_cast<double>(r.integer(f["count"], k + ".count", 1, 100000));
      Fault fault;
      try {
        fault = make_fault(*kind, port, amount);
      } catch (const std::invalid_argument& e) {
        r.fail(k, e.what());
      }
      if (f["at_s"] && f["at_step"]) r.fail(k, "give at_s or at_step, not both");
      if (f["at_s"]) fault.at_s = r.number(f["at_s"], k + ".at_s", Bounds::in(0.0, 1e9, "seconds"));
      if (f["at_step"]) fault.at_s = static_cast<double>(r.integer(f["at_step"], k + ".at_step", 0, 1000000000L)) * w.step_s;
      s.faults.push_back(fault);
    }
    std::stable_sort(s.faults.begin(), s.faults.end(), [](const Fault& a, const Fault& b) { return a.at_s < b.at_s; });
  }

  try {
    const World check(w);
  } catch (const std::invalid_argument& e) {
    r.fail("sim", e.what());
  }
  return s;
}

Scenario load_scenario(const fs::path& file) {
  return scenario_from_deployment(config::load_deployment(file));
}

}  // namespace uwb::sim
