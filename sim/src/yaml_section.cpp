#include "yaml_section.hpp"

#include <cmath>

namespace uwb::sim::detail {

void YamlReader::fail(const std::string& key, const std::string& problem) const {
  throw config::ConfigError(file_ + ": " + key + ": " + problem);
}

void YamlReader::require_map(const YAML::Node& n, const std::string& key) const {
  if (!n.IsMap()) fail(key, "expected a mapping of keys");
}

void YamlReader::require_list(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence()) fail(key, "expected a list");
}

void YamlReader::only_keys(const YAML::Node& n, const std::string& key, const config::KnownKeys& known) const {
  config::check_keys(n, known, file_, key);
}

double YamlReader::number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(key, "expected a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(key, "expected a finite number, got '" + n.Scalar() + "'");
  return v;
}

double YamlReader::number_in(const YAML::Node& n, const std::string& key, double lo, double hi) const {
  const double v = number(n, key);
  if (v < lo || v > hi) {
    fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + n.Scalar());
  }
  return v;
}

long YamlReader::integer(const YAML::Node& n, const std::string& key, long lo, long hi) const {
  if (!n.IsScalar()) fail(key, "expected an integer");
  long v = 0;
  try {
    v = n.as<long>();
  } catch (const YAML::Exception&) {
    fail(key, "expected an integer, got '" + n.Scalar() + "'");
  }
  if (v < lo || v > hi) {
    fail(key, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + n.Scalar());
  }
  return v;
}

std::string YamlReader::string(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(key, "expected a string");
  return n.Scalar();
}

Eigen::Vector3d YamlReader::vec3(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence() || n.size() != 3) fail(key, "expected a list [x, y, z] in metres");
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) v[static_cast<Eigen::Index>(i)] = number(n[i], key + "[" + std::to_string(i) + "]");
  return v;
}

std::vector<double> YamlReader::numbers(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence()) fail(key, "expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(number(n[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace uwb::sim::detail
