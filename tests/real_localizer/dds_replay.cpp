#include "dds_replay.hpp"

#include <cmath>

#include "uwb/dds/stamp.hpp"

namespace uwb::real_data {

builtin_interfaces::msg::Time stamp_of(double t_s) {
  const long long us = std::llround((kStampBaseS + t_s) * 1e6);
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<std::int32_t>(us / 1000000));
  t.nanosec(static_cast<std::uint32_t>(us % 1000000) * 1000u);
  return t;
}

uwb_msgs::msg::RangeArray ranges_of(const TagUpdate& u, const std::string& network) {
  uwb_msgs::msg::RangeArray ra;
  ra.header(dds::make_header(network, stamp_of(u.stamp_s)));
  for (const localization::AnchorRange& r : u.ranges) {
    uwb_msgs::msg::Range out;
    out.stamp(ra.header().stamp());
    out.initiator(u.tag);
    out.responder(r.anchor_id);
    out.kind(uwb_msgs::msg::Range_Constants::KIND_ANCHOR_TAG);
    out.distance(static_cast<float>(r.distance_m));
    out.stddev(static_cast<float>(r.stddev_m));
    out.samples(1);
    ra.ranges().push_back(out);
  }
  return ra;
}

FixKey key_of(const TagUpdate& u) {
  const builtin_interfaces::msg::Time t = stamp_of(u.stamp_s);
  return FixKey{u.tag, t.sec(), t.nanosec()};
}

}  // namespace uwb::real_data
