// The tag updates of one /uwb/ranges sample, as the localizer and the calibrator both read them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <builtin_interfaces/msg/Time.h>
#include <uwb_msgs/msg/RangeArray.h>

#include "uwb/dds/stamp.hpp"

namespace uwb::dds {

// Groups the anchor-tag ranges of `sample` into tag updates: one per tag (the initiator), in
// ascending tag order, each with that tag's ranges in the sample's order and stamped with the
// first of them's stamp, or the sample's header stamp where that range has none. Returns the
// number of the sample's other ranges (anchor-anchor: nobody's tag update).
//
// `Update` is a plain struct with members `tag`, `stamp_s` and `ranges`, a vector of a type built
// as {responder, distance, stddev} (uwb::localization::TagUpdate, uwb::calibration::TagUpdate).
// `updates` is resized to the number of tags; entries it already had are reused with their
// ranges' capacity, so a caller that keeps it across samples allocates nothing once it has grown.
// `stamps`, when given, gets each update's stamp as the message carries it (same index).
template <class Update>
std::size_t group_tag_updates(const uwb_msgs::msg::RangeArray& sample, std::vector<Update>& updates,
                              std::vector<builtin_interfaces::msg::Time>* stamps = nullptr) {
  namespace msg = uwb_msgs::msg;
  std::size_t count = 0;  // updates[0, count): the tags so far, in ascending order
  std::size_t other = 0;
  for (const msg::Range& range : sample.ranges()) {
    if (range.kind() != msg::Range_Constants::KIND_ANCHOR_TAG) {
      ++other;
      continue;
    }
    const auto begin = updates.begin();
    const auto end = begin + static_cast<std::ptrdiff_t>(count);
    auto at = std::lower_bound(begin, end, range.initiator(),
                               [](const Update& u, std::uint16_t tag) { return u.tag < tag; });
    if (at == end || at->tag != range.initiator()) {
      // A new tag: the first unused entry is moved into its place (no copy of any ranges).
      const std::ptrdiff_t index = at - begin;
      if (count == updates.size()) updates.emplace_back();
      if (stamps && count >= stamps->size()) stamps->resize(count + 1);
      const auto first = updates.begin() + index, spare = updates.begin() + static_cast<std::ptrdiff_t>(count);
      std::rotate(first, spare, spare + 1);
      const bool stamped = range.stamp().sec() != 0 || range.stamp().nanosec() != 0;
      const builtin_interfaces::msg::Time& stamp = stamped ? range.stamp() : sample.header().stamp();
      if (stamps) {
        const auto s = stamps->begin() + index, spare_stamp = stamps->begin() + static_cast<std::ptrdiff_t>(count);
        std::rotate(s, spare_stamp, spare_stamp + 1);
        *s = stamp;
      }
      at = first;
      at->tag = range.initiator();
      at->stamp_s = to_seconds(stamp);
      at->ranges.clear();
      ++count;
    }
    at->ranges.push_back({range.responder(), range.distance(), range.stddev()});
  }
  updates.resize(count);
  if (stamps) stamps->resize(count);
  return other;
}

}  // namespace uwb::dds
