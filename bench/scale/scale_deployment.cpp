#include "scale_deployment.hpp"

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace uwb::bench {

namespace {
constexpr double kAnchorHeight = 0.3;
constexpr double kTagHeight = 1.0;
constexpr uint16_t kFirstTag = 0x1000;
}  // namespace

ScaleDeployment make_scale_deployment(const ScaleLayout& l) {
  if (l.anchors < 3) throw std::invalid_argument("--anchors: need at least 3");
  if (l.anchors > 4000) throw std::invalid_argument("--anchors: at most 4000");
  if (l.tags < 1 || l.tags > 0xFFFF - kFirstTag) throw std::invalid_argument("--tags: 1 to 61439");
  if (!(l.rate_hz >= 1.0 / 60.0 && l.rate_hz <= 100.0))
    throw std::invalid_argument("--rate-hz: 1/60 to 100 (the PANS stream period is 0.01 s to 60 s)");
  if (l.max_anchors < 3) throw std::invalid_argument("max_anchors: need at least 3 for a fix");
  if (l.port_dir.empty()) throw std::invalid_argument("port_dir is empty");

  ScaleDeployment d;
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(l.anchors))));
  for (int i = 0; i < l.anchors; ++i) {
    d.anchor_ids.push_back(static_cast<uint16_t>(i + 1));
    d.anchor_positions.emplace_back((i % side) * l.spacing_m, (i / side) * l.spacing_m, kAnchorHeight);
  }
  // The tags stay inside the box the anchors span (rows may be incomplete: use the filled rows).
  const int rows = (l.anchors + side - 1) / side;
  const double max_x = (side - 1) * l.spacing_m;
  const double max_y = (rows - 1) * l.spacing_m;  // rows >= 2 for 3 or more anchors
  std::mt19937_64 rng(l.seed);
  std::uniform_real_distribution<double> ux(0.0, max_x), uy(0.0, max_y);

  std::ostringstream y;
  y << "# bench_scale: " << l.anchors << " anchors, " << l.tags << " PANS tags at " << l.rate_hz << " Hz\n";
  y << "domain_id: " << l.domain_id << "\nnetwork: scale\n";
  y << "anchors:\n";
  for (int i = 0; i < l.anchors; ++i) {
    const auto& p = d.anchor_positions[static_cast<size_t>(i)];
    y << fmt::format("  - {{id: {}, height: {}, position: [{}, {}, {}]}}\n", d.anchor_ids[static_cast<size_t>(i)],
                     kAnchorHeight, p.x(), p.y(), p.z());
  }
  y << "calibrator: {dimensions: 2, period_s: 0}\n";
  y << "localizer: {dimensions: 2, tag_height: " << kTagHeight << ", shards: " << l.shards << "}\n";
  y << "devices:\n";
  for (int i = 0; i < l.tags; ++i) {
    const auto id = static_cast<uint16_t>(kFirstTag + i);
    d.tag_ids.push_back(id);
    d.tag_ports.push_back(fmt::format("{}/tag{:04x}", l.port_dir, id));
    y << fmt::format("  - {{port: {}, protocol: pans-shell, role: tag, id: 0x{:04X}}}\n", d.tag_ports.back(), id);
  }
  y << "sim:\n  seed: " << l.seed << "\n  step_s: 1.0\n  steps: 0\n";
  y << fmt::format("  area: {{min: [-5.0, -5.0, 0.0], max: [{}, {}, 2.0]}}\n", max_x + 5.0, max_y + 5.0);
  y << "  tags:\n";
  for (int i = 0; i < l.tags; ++i) {
    y << fmt::format("    - {{id: 0x{:04X}, position: [{:.3f}, {:.3f}, {}], motion: {{model: random_walk, noise: 0.05, "
                     "max_step: 0.1}}}}\n",
                     d.tag_ids[static_cast<size_t>(i)], ux(rng), uy(rng), kTagHeight);
  }
  // Clean ranging: every update can be solved, so every update due is a fix due.
  y << "  ranging:\n    tags: {sigma: 0.05, quantum: 0.001, nlos_probability: 0, dropout_probability: 0}\n";
  y << fmt::format("  pans: {{max_anchors: {}, anchor_positions: true, stream_period_s: {}}}\n", l.max_anchors,
                   1.0 / l.rate_hz);
  d.yaml = y.str();
  return d;
}

}  // namespace uwb::bench
