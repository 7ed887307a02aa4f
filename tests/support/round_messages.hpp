// Test rounds on the wire: a RangeArray of every ordered inter-anchor pair of `truth`, the way a
// bridge publishes a tiers-autocal round. Anchor ids are 1..N in `truth` order. Header-only: the
// test links uwb_dds for the message types.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <uwb_msgs/msg/RangeArray.h>

#include "uwb/dds/stamp.hpp"

namespace uwb::test {

// distance = true distance + N(0, mean_noise_sigma); stddev = reported_stddev; samples = samples.
inline uwb_msgs::msg::RangeArray inter_anchor_round(const std::vector<Eigen::Vector3d>& truth, uint32_t round,
                                                    const std::string& frame, double mean_noise_sigma,
                                                    double reported_stddev, uint16_t samples, std::mt19937_64& rng) {
  namespace msg = uwb_msgs::msg;
  std::normal_distribution<double> noise(0.0, mean_noise_sigma);
  msg::RangeArray ra;
  ra.header(uwb::dds::make_header(frame));
  ra.round(round);
  for (size_t i = 0; i < truth.size(); ++i)
    for (size_t j = 0; j < truth.size(); ++j) {
      if (i == j) continue;
      msg::Range r;
      r.stamp(ra.header().stamp());
      r.initiator(static_cast<uint16_t>(i + 1));
      r.responder(static_cast<uint16_t>(j + 1));
      r.kind(msg::Range_Constants::KIND_ANCHOR_ANCHOR);
      r.distance(static_cast<float>((truth[i] - truth[j]).norm() + noise(rng)));
      r.stddev(static_cast<float>(reported_stddev));
      r.samples(samples);
      ra.ranges().push_back(r);
    }
  return ra;
}

}  // namespace uwb::test
