#include "uwb/config/known_keys.hpp"

#include <algorithm>

#include <yaml-cpp/yaml.h>

#include "uwb/config/deployment.hpp"

namespace uwb::config {
namespace {

// Optimal string alignment distance (Damerau-Levenshtein without repeated edits of a substring).
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

}  // namespace

std::string nearest_key(const std::string& key, const KnownKeys& known) {
  std::string best;
  size_t best_distance = 0;
  for (const std::string& k : known) {
    const size_t dist = edit_distance(key, k);
    if (best.empty() || dist < best_distance) {
      best = k;
      best_distance = dist;
    }
  }
  return best;
}

void check_keys(const YAML::Node& map, const KnownKeys& known, const std::string& file,
                const std::string& path) {
  if (!map.IsMap()) return;
  for (const auto& kv : map) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("(not a name)");
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    const std::string where = path.empty() ? key : path + "." + key;
    throw ConfigError(file + ": " + where + ": unknown key (did you mean " + nearest_key(key, known) + "?)");
  }
}

}  // namespace uwb::config
