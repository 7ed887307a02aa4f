// Test samples: every field set to a value other than its default, every value distinct within a
// sample (so two fields swapped on the wire cannot go unnoticed), sequences of several elements,
// strings of odd lengths (which misalign what follows them in CDR) and a non-ASCII byte.
// Different seeds give different samples.
#pragma once

#include "flatten_fast.hpp"

namespace uwb::interop {

void fill_sample(geometry_msgs::msg::PoseWithCovarianceStamped& m, int seed);
void fill_sample(uwb_msgs::msg::Range& m, int seed);
void fill_sample(uwb_msgs::msg::RangeArray& m, int seed);
void fill_sample(uwb_msgs::msg::CalibrationCommand& m, int seed);
void fill_sample(uwb_msgs::msg::CalibrationStatus& m, int seed);
void fill_sample(uwb_msgs::msg::Anchor& m, int seed);
void fill_sample(uwb_msgs::msg::AnchorMap& m, int seed);
void fill_sample(uwb_msgs::msg::TagFix& m, int seed);
void fill_sample(tf2_msgs::msg::TFMessage& m, int seed);
void fill_sample(visualization_msgs::msg::MarkerArray& m, int seed);

template <typename Message>
Message make_sample(int seed) {
  Message m;
  fill_sample(m, seed);
  return m;
}

}  // namespace uwb::interop
