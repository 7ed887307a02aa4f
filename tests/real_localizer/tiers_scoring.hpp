// The TIERS tags' scores of issue #25: per tag, the product against the simple fit, the first
// updates of each tag against the rest, and how often (and by how much) the product is worse than
// the simple fit on the same update.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "replay.hpp"

namespace uwb::real_data {

inline constexpr int kFirstUpdates = 10;  // "the first 10 updates of each tag"

// Horizontal errors of some updates (no fix: counted, not averaged).
struct Figures {
  int updates = 0, fixed = 0;
  double mean_m = 0.0, p95_m = 0.0;
  double first_mean_m = 0.0, first_worst_m = 0.0;  // the tag's first kFirstUpdates updates
  double first_se_m = 0.0;                         // the standard error of first_mean_m
  double rest_mean_m = 0.0, rest_p95_m = 0.0;      // its updates after those
};

// Updates where the product's error is above the simple fit's (or it has no fix where the simple
// fit has one: counted, excess not averaged).
struct Worse {
  int updates = 0, compared = 0;
  double mean_excess_m = 0.0, max_excess_m = 0.0;
};

struct TagFigures {
  std::uint16_t tag = 0;
  Figures product, simple;
  Worse worse;
};

struct Comparison {
  std::vector<TagFigures> tags;
  Figures product, simple;  // every update of every tag (first/rest: of each tag, pooled)
  Worse worse;
};

// `product` and `simple` replayed the same updates (run's, in the same order).
Comparison compare(const Run& run, const Score& product, const Score& simple, const std::vector<std::uint16_t>& tags);

// "[tiers] ..." lines: per tag and over all; `name` is what was compared with the simple fit.
void print(const Comparison& c, const std::string& name = "product");

}  // namespace uwb::real_data
