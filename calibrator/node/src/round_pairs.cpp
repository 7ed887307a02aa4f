#include "uwb/calibrator_node/round_pairs.hpp"

#include <algorithm>
#include <cstdint>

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

}  // namespace uwb::calibrator_node
