#include "uwb/calibrator_node/round_pairs.hpp"

#include <algorithm>
#include <cstdint>
#include <map>

#include "uwb/dds/stamp.hpp"

namespace uwb::calibrator_node {

std::vector<calibration::PairRange> round_pairs(const uwb_msgs::msg::RangeArray& round) {
  namespace msg = uwb_msgs::msg;
  std::vector<calibration::PairRange> pairs;
  for (const msg::Range& r : round.ranges()) {
    if (r.kind() != msg::Range_Constants::KIND_ANCHOR_ANCHOR) continue;
    calibration::PairRange p;
    p.from = r.initiator();
    p.to = r.responder();
    p.distance_m = r.distance();
    p.stddev_m = r.stddev();
    p.samples = std::max<uint32_t>(1, r.samples());
    pairs.push_back(p);
  }
  return pairs;
}

std::vector<calibration::TagUpdate> tag_updates(const uwb_msgs::msg::RangeArray& ranges) {
  namespace msg = uwb_msgs::msg;
  std::map<uint16_t, calibration::TagUpdate> by_tag;
  for (const msg::Range& r : ranges.ranges()) {
    if (r.kind() != msg::Range_Constants::KIND_ANCHOR_TAG) continue;
    calibration::TagUpdate& u = by_tag[r.initiator()];
    u.tag = r.initiator();
    if (u.ranges.empty()) {
      const bool stamped = r.stamp().sec() != 0 || r.stamp().nanosec() != 0;
      u.stamp_s = dds::to_seconds(stamped ? r.stamp() : ranges.header().stamp());
    }
    u.ranges.push_back({r.responder(), r.distance(), r.stddev()});
  }
  std::vector<calibration::TagUpdate> out;
  for (auto& [tag, update] : by_tag) out.push_back(std::move(update));
  return out;
}

}  // namespace uwb::calibrator_node
