// What the bridge hands to the DDS node: plain structs close to the contract's Range / RangeArray
// messages (docs/interfaces.md, Messages), plus the per-device range correction of the deployment file.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "uwb/bridge/clock.hpp"

namespace uwb::bridge {

enum class RangeKind : uint8_t { AnchorAnchor = 0, AnchorTag = 1 };  // = Range.KIND_*

struct Range {
  uint16_t initiator = 0;  // anchor id, or the tag's short address for AnchorTag
  uint16_t responder = 0;  // anchor id
  RangeKind kind = RangeKind::AnchorAnchor;
  float distance = 0.0f;   // metres, after the range correction
  float stddev = 0.0f;     // metres; 0 = unknown
  uint16_t samples = 0;    // measurements averaged into distance
  uint8_t quality = 0;     // 0..100; 0 = unknown
};

// The device's own position estimate (PANS `POS,...` or TLV 0x41), metres; quality 0..100.
struct ReportedPosition {
  double x = 0.0, y = 0.0, z = 0.0;
  uint8_t quality = 0;
};

// One RangeArray's worth: a whole calibration round (round != 0) or one streamed tag update.
struct RangeBatch {
  TimePoint stamp{};        // monotonic time at which the bytes completing it arrived
  uint32_t round = 0;       // tiers-autocal: the session's round counter (1, 2, ...); 0 = streamed
  bool requested = false;   // tiers-autocal: answers this session's start_round() (not aborted/late)
  std::vector<Range> ranges;
  std::optional<ReportedPosition> position;  // what the device itself reported, if anything
};

// corrected = raw * scale + offset (metres), per device (DeviceConfig::range_scale/range_offset).
struct RangeCorrection {
  double scale = 1.0;
  double offset = 0.0;

  // The corrected distance, or nullopt when it is not finite or negative (such a range is
  // rejected by the sessions and counted in DeviceStatus::ranges_rejected).
  std::optional<double> distance(double raw_m) const;
  // A standard deviation scales with |scale|; the offset does not change it.
  double stddev(double raw_sd_m) const;
};

}  // namespace uwb::bridge
