// What the localizer says on /diagnostics once a second: WARN while it has no map (tag updates
// waiting for one) or gets tag updates but gives no fix, OK with the fix rate otherwise. The
// values: the fix rate over the last period, the shard and the shards alive (when sharded), the map in use, outliers left out, the counters.
#pragma once

#include <cstddef>
#include <string>

#include "uwb/dds/diagnostics.hpp"
#include "uwb/dds/tag_shards.hpp"
#include "uwb/localizer_node/localizer_node.hpp"

namespace uwb::localizer_node {

struct LocalizerFacts {
  std::string network;
  Stats now;            // the counters now ...
  Stats before;         // ... and one period ago
  double period_s = 1;  // between the two
  bool has_map = false;
  std::size_t tags = 0;  // tags seen so far
  // localizer.shards > 1: this process's shard, and the shards it takes as alive.
  int shard = 0;
  int shards = 1;
  dds::ShardMask shards_alive = 1;
};

dds::Diagnostic localizer_health(const LocalizerFacts& facts);

}  // namespace uwb::localizer_node
