// The one reader of YAML documents (deployment files with their security:, sim: and launch:
// sections; any other document, e.g. a state file, through load()): typed getters that check what
// they read, and one error line for every problem,
//   <file>: <key path>: <problem>
// e.g. "site.yaml: calibrator.dimensions: must be in 2..3, got 4". Bounds print as plain numbers
// (0.001, 3600), never as "0.001000". Unknown keys of a mapping are refused, naming the nearest
// known key: a typo (calibrator.perod_s) must not start a process with the default silently kept.
// Every section reader lists its keys next to the code that reads them and checks them once per
// mapping (require_map() or check_keys()).
#pragma once

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

namespace uwb::config {

using KnownKeys = std::vector<std::string>;

// The known key nearest to `key` by edit distance (insertions, deletions, substitutions and
// transpositions of neighbours); ties go to the first in `known`. Empty when `known` is.
std::string nearest_key(const std::string& key, const KnownKeys& known);

// Throws ConfigError("<file>: <path>.<key>: unknown key (did you mean <nearest>?)") for the first
// key of the mapping `map` not in `known`; `path` is the mapping's key path ("" at the top level).
// A node that is not a mapping is left to the caller.
void check_keys(const YAML::Node& map, const KnownKeys& known, const std::string& file,
                const std::string& path);

// `v` as the shortest plain decimal that reads back as the same double: 0.001, 3600, -0.5, 1000000.
std::string plain_number(double v);

// The values a number may take: lo..hi, each end included unless it is open, with the unit that
// follows the numbers in the message ("metres", "seconds", "Hz"; empty for none). An infinite end
// is no bound. The message reads "must be in 0..10 metres", "must be > 0", "must be >= 0 seconds",
// "must be > 0 and <= 1000 Hz", followed by ", got <value>" and the note, if any, in parentheses
// (what a boundary value means: "0 = only on command").
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  std::string unit;
  std::string note;

  static Bounds in(double lo, double hi, std::string unit = {}) { return {lo, hi, false, false, std::move(unit), {}}; }
  static Bounds at_least(double lo, std::string unit = {}) {
    return {lo, std::numeric_limits<double>::infinity(), false, false, std::move(unit), {}};
  }
  static Bounds positive(std::string unit = {}) {
    return {0.0, std::numeric_limits<double>::infinity(), true, false, std::move(unit), {}};
  }
  // (lo, hi]: above lo, up to hi.
  static Bounds above_up_to(double lo, double hi, std::string unit = {}) {
    return {lo, hi, true, false, std::move(unit), {}};
  }
  // The problem for `value` (its text as written): "must be in 0..10 metres, got 11 (note)".
  std::string problem(const std::string& value) const;

  Bounds with_note(std::string text) const {
    Bounds b = *this;
    b.note = std::move(text);
    return b;
  }

  bool contains(double v) const;
  // "in 0..10 metres", "> 0", ">= 0 seconds", "> 0 and <= 1000 Hz".
  std::string describe() const;
};

// Reads the nodes of one document; every failure throws ConfigError (uwb/config/deployment.hpp)
// with the line "<file>: <key>: <problem>". `key` is the node's key path as the user would write
// it: "calibrator.period_s", "anchors[2].position". Relative paths resolve against `base_dir`.
class YamlReader {
 public:
  explicit YamlReader(std::string file, std::filesystem::path base_dir = {});

  const std::string& file() const { return file_; }
  const std::filesystem::path& base_dir() const { return base_dir_; }

  // Parses a whole document: "<file>: line N: not valid YAML: <why>" when it is not YAML.
  YAML::Node parse(const std::string& text) const;
  // Reads and parses `file()`: "<file>: cannot read: <why>" when it cannot be read.
  YAML::Node load() const;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;

  // A mapping of exactly the keys `known` ("expected a mapping of keys", or an unknown key with the
  // nearest known one).
  void require_map(const YAML::Node& n, const std::string& key, const KnownKeys& known) const;
  // Only the unknown-key check, for a mapping already checked in the caller's own words.
  void check_keys(const YAML::Node& n, const std::string& key, const KnownKeys& known) const;
  void require_list(const YAML::Node& n, const std::string& key) const;

  // A finite number.
  double number(const YAML::Node& n, const std::string& key) const;
  double number(const YAML::Node& n, const std::string& key, const Bounds& bounds) const;
  // A whole number in lo..hi.
  long integer(const YAML::Node& n, const std::string& key, long lo, long hi) const;
  bool boolean(const YAML::Node& n, const std::string& key) const;
  std::string string(const YAML::Node& n, const std::string& key) const;
  // A non-empty path, absolute or made absolute against base_dir(), lexically normal.
  std::string path(const YAML::Node& n, const std::string& key) const;
  // A number of seconds within `bounds`, rounded to the millisecond.
  std::chrono::milliseconds seconds(const YAML::Node& n, const std::string& key, const Bounds& bounds) const;
  // [x, y, z] in metres.
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& key) const;
  // A list of finite numbers; with `count`, exactly that many.
  std::vector<double> numbers(const YAML::Node& n, const std::string& key) const;
  std::vector<double> numbers(const YAML::Node& n, const std::string& key, std::size_t count) const;

 private:
  template <typename T>
  T scalar(const YAML::Node& n, const std::string& key, const char* what) const;

  std::string file_;
  std::filesystem::path base_dir_;
};

}  // namespace uwb::config
