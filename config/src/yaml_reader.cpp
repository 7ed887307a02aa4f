#include "uwb/config/yaml_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "uwb/config/deployment.hpp"

namespace uwb::config {
namespace {

namespace fs = std::filesystem;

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

std::string index_key(const std::string& key, size_t i) { return key + "[" + std::to_string(i) + "]"; }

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

std::string plain_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // Fixed notation, shortest digits that read back exactly: no exponent, no trailing zeros.
  char buf[400];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  if (ec != std::errc()) return std::to_string(v);
  return std::string(buf, end);
}

bool Bounds::contains(double v) const {
  const bool above_lo = lo_open ? v > lo : v >= lo;
  const bool below_hi = hi_open ? v < hi : v <= hi;
  return above_lo && below_hi;
}

std::string Bounds::describe() const {
  const std::string u = unit.empty() ? "" : " " + unit;
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi && !lo_open && !hi_open) return "in " + plain_number(lo) + ".." + plain_number(hi) + u;
  const std::string lower = std::string(lo_open ? "> " : ">= ") + plain_number(lo);
  const std::string upper = std::string(hi_open ? "< " : "<= ") + plain_number(hi);
  if (has_lo && has_hi) return lower + " and " + upper + u;
  if (has_lo) return lower + u;
  if (has_hi) return upper + u;
  return "a number";
}

std::string Bounds::problem(const std::string& value) const {
  return "must be " + describe() + ", got " + value + (note.empty() ? "" : " (" + note + ")");
}

YamlReader::YamlReader(std::string file, fs::path base_dir)
    : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

YAML::Node YamlReader::parse(const std::string& text) const {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file_ + ": line " + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
}

YAML::Node YamlReader::load() const {
  std::error_code ec;
  if (!fs::exists(file_, ec)) throw ConfigError(file_ + ": cannot read: no such file");
  if (fs::is_directory(file_, ec)) throw ConfigError(file_ + ": cannot read: is a directory");
  std::ifstream in(file_);
  if (!in) throw ConfigError(file_ + ": cannot read: " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str());
}

void YamlReader::fail(const std::string& key, const std::string& problem) const {
  throw ConfigError(file_ + ": " + key + ": " + problem);
}

void YamlReader::require_map(const YAML::Node& n, const std::string& key, const KnownKeys& known) const {
  if (!n.IsMap()) fail(key, "expected a mapping of keys");
  check_keys(n, key, known);
}

void YamlReader::check_keys(const YAML::Node& n, const std::string& key, const KnownKeys& known) const {
  config::check_keys(n, known, file_, key);
}

void YamlReader::require_list(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence()) fail(key, "expected a list");
}

template <typename T>
T YamlReader::scalar(const YAML::Node& n, const std::string& key, const char* what) const {
  if (!n.IsScalar()) fail(key, std::string("expected ") + what);
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    fail(key, std::string("expected ") + what + ", got '" + n.Scalar() + "'");
  }
}

double YamlReader::number(const YAML::Node& n, const std::string& key) const {
  const double v = scalar<double>(n, key, "a number");
  if (!std::isfinite(v)) fail(key, "expected a finite number, got '" + n.Scalar() + "'");
  return v;
}

double YamlReader::number(const YAML::Node& n, const std::string& key, const Bounds& bounds) const {
  const double v = number(n, key);
  if (!bounds.contains(v)) fail(key, bounds.problem(n.Scalar()));
  return v;
}

long YamlReader::integer(const YAML::Node& n, const std::string& key, long lo, long hi) const {
  const long v = scalar<long>(n, key, "an integer");
  if (v < lo || v > hi)
    fail(key, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + std::to_string(v));
  return v;
}

bool YamlReader::boolean(const YAML::Node& n, const std::string& key) const {
  return scalar<bool>(n, key, "true or false");
}

std::string YamlReader::string(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(key, "expected a string");
  return n.Scalar();
}

std::string YamlReader::path(const YAML::Node& n, const std::string& key) const {
  const std::string s = string(n, key);
  if (s.empty()) fail(key, "expected a path, got an empty string");
  const fs::path p(s);
  return (p.is_absolute() ? p : base_dir_ / p).lexically_normal().string();
}

std::chrono::milliseconds YamlReader::seconds(const YAML::Node& n, const std::string& key,
                                              const Bounds& bounds) const {
  const double s = scalar<double>(n, key, "a number of seconds");
  if (!std::isfinite(s) || !bounds.contains(s)) fail(key, bounds.problem(n.Scalar()));
  return std::chrono::milliseconds(std::lround(s * 1000.0));
}

Eigen::Vector3d YamlReader::vec3(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence() || n.size() != 3) fail(key, "expected a list [x, y, z] in metres");
  Eigen::Vector3d v;
  for (size_t i = 0; i < 3; ++i) v[static_cast<Eigen::Index>(i)] = number(n[i], index_key(key, i));
  return v;
}

std::vector<double> YamlReader::numbers(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence()) fail(key, "expected a list of numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) out.push_back(number(n[i], index_key(key, i)));
  return out;
}

std::vector<double> YamlReader::numbers(const YAML::Node& n, const std::string& key, size_t count) const {
  if (!n.IsSequence() || n.size() != count) fail(key, "expected a list of " + std::to_string(count) + " numbers");
  return numbers(n, key);
}

}  // namespace uwb::config
