#include "tiers_data.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "rigid_alignment.hpp"
#include "uwb/config/deployment.hpp"

namespace uwb::real_data {
namespace {

// Lines of a whitespace table, '#' comments and blank lines skipped.
std::vector<std::vector<std::string>> table(const std::string& path, std::size_t columns) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open");
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::vector<std::string> row;
    for (std::string w; in >> w;) row.push_back(w);
    if (row.empty()) continue;
    if (row.size() < columns) throw std::runtime_error(path + ": short line: " + line);
    rows.push_back(row);
  }
  return rows;
}

std::uint16_t id_of(const std::string& s) { return static_cast<std::uint16_t>(std::stoi(s)); }

}  // namespace

TiersSet load_tiers(const std::string& dir) {
  TiersSet set;
  const config::Deployment d = config::load_deployment(dir + "/deploy.yaml");
  for (const auto& a : d.anchors) {
    calibration::AnchorSpec s;
    s.id = a.id;
    s.height = a.height;
    set.anchors.push_back(s);
  }
  for (const auto& r : table(dir + "/truth.txt", 4))
    set.truth[id_of(r[0])] = Eigen::Vector3d(std::stod(r[1]), std::stod(r[2]), std::stod(r[3]));
  for (const auto& r : table(dir + "/round.txt", 5))
    set.round.push_back({id_of(r[0]), id_of(r[1]), std::stod(r[2]), std::stod(r[3]),
                         static_cast<std::uint32_t>(std::stoul(r[4]))});
  for (const auto& r : table(dir + "/samples.txt", 4))
    set.samples.push_back({std::stod(r[0]), id_of(r[1]), id_of(r[2]), std::stod(r[3])});
  return set;
}

std::vector<calibration::PairRange> window_round(const TiersSet& set, double t0_s, double length_s) {
  struct Sum {
    double s = 0.0, s2 = 0.0;
    std::uint32_t n = 0;
  };
  std::map<std::pair<std::uint16_t, std::uint16_t>, Sum> pairs;
  for (const auto& x : set.samples) {
    if (x.t_s < t0_s || x.t_s >= t0_s + length_s || x.from >= x.to) continue;
    Sum& p = pairs[{x.from, x.to}];
    p.s += x.range_m;
    p.s2 += x.range_m * x.range_m;
    ++p.n;
  }
  std::vector<calibration::PairRange> round;
  for (const auto& [key, p] : pairs) {
    const double mean = p.s / p.n;
    const double var = p.n > 1 ? std::max(p.s2 / p.n - mean * mean, 0.0) : 0.0;
    round.push_back({key.first, key.second, mean, std::sqrt(var), p.n});
  }
  return round;
}

double rigid_error_2d(const std::vector<calibration::AnchorEstimate>& map,
                      const std::map<std::uint16_t, Eigen::Vector3d>& truth) {
  std::vector<Eigen::Vector2d> m, t;
  for (const auto& a : map) {
    m.push_back(a.position.head<2>());
    t.push_back(truth.at(a.id).head<2>());
  }
  return test::aligned_error_2d(m, t, false);
}

double max_shift_2d(const std::vector<calibration::AnchorEstimate>& a, const std::vector<calibration::AnchorEstimate>& b) {
  double worst = 0.0;
  for (const auto& x : a)
    for (const auto& y : b)
      if (x.id == y.id) worst = std::max(worst, (x.position - y.position).head<2>().norm());
  return worst;
}

}  // namespace uwb::real_data
