// Unknown keys of a deployment file's mapping are refused, naming the nearest known key: a typo
// (calibrator.perod_s) must not start a process with the default silently kept. Every section
// reader lists its keys next to the code that reads them and calls check_keys() once per mapping.
#pragma once

#include <string>
#include <vector>

namespace YAML {
class Node;
}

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

}  // namespace uwb::config
