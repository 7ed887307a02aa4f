// What the security tests publish: a calibration round of four anchors, tag ranges, commands.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <uwb_msgs/msg/CalibrationCommand.h>
#include <uwb_msgs/msg/RangeArray.h>

#include "round_messages.hpp"
#include "security_keys.hpp"
#include "uwb/dds/stamp.hpp"

namespace uwb::test::security {

// In the paper's gauge (anchor 1 at the origin, 2 on +x, 3 at +y); odd coordinates so that the
// distances' float bytes are unlikely to turn up anywhere by chance.
inline const std::vector<Eigen::Vector3d> kTruth = {
    {0, 0, 0}, {7.3421, 0, 0}, {6.1173, 6.8317, 0}, {-0.9133, 5.7291, 0}};

// One round: every ordered pair, 5 samples of 2 cm each (seeded).
inline uwb_msgs::msg::RangeArray round_of(uint32_t round) {
  std::mt19937_64 rng(round);
  return uwb::test::inter_anchor_round(kTruth, round, kNetwork, 0.02 / 2.236, 0.02, 5, rng);
}

// Noise-free ranges of tag `tag` at `p` to every anchor (round 0: streamed tag ranges).
inline uwb_msgs::msg::RangeArray tag_ranges(uint16_t tag, const Eigen::Vector3d& p) {
  namespace msg = uwb_msgs::msg;
  msg::RangeArray ra;
  ra.header(uwb::dds::make_header(kNetwork));
  ra.round(0);
  for (size_t i = 0; i < kTruth.size(); ++i) {
    msg::Range r;
    r.stamp(ra.header().stamp());
    r.initiator(tag);
    r.responder(static_cast<uint16_t>(i + 1));
    r.kind(msg::Range_Constants::KIND_ANCHOR_TAG);
    r.distance(static_cast<float>((p - kTruth[i]).norm()));
    r.stddev(0.02f);
    r.samples(1);
    ra.ranges().push_back(r);
  }
  return ra;
}

inline uwb_msgs::msg::CalibrationCommand start_command(uint32_t request_id) {
  uwb_msgs::msg::CalibrationCommand c;
  c.header(uwb::dds::make_header(kNetwork));
  c.command(uwb_msgs::msg::CalibrationCommand_Constants::START);
  c.request_id(request_id);
  return c;
}

}  // namespace uwb::test::security
