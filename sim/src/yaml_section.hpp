// Reading the sim: section with one-line errors "<file>: <key>: <problem>" (private to sim/).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <uwb/config/deployment.hpp>
#include <uwb/config/known_keys.hpp>

namespace uwb::sim::detail {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;

  void require_map(const YAML::Node& n, const std::string& key) const;
  void require_list(const YAML::Node& n, const std::string& key) const;
  // Fails on a key of `n` not in `known`, naming the nearest (uwb/config/known_keys.hpp).
  void only_keys(const YAML::Node& n, const std::string& key, const config::KnownKeys& known) const;

  double number(const YAML::Node& n, const std::string& key) const;
  double number_in(const YAML::Node& n, const std::string& key, double lo, double hi) const;
  long integer(const YAML::Node& n, const std::string& key, long lo, long hi) const;
  std::string string(const YAML::Node& n, const std::string& key) const;
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& key) const;
  std::vector<double> numbers(const YAML::Node& n, const std::string& key) const;

 private:
  std::string file_;
};

}  // namespace uwb::sim::detail
