#include "uwb/calibration/calibrator.hpp"

#include <algorithm>

namespace uwb::calibration {

std::vector<CarriedOffset> carry_offsets(const std::vector<AnchorEstimate>& map, double dt_s, const OffsetCarry& carry) {
  std::vector<CarriedOffset> offsets;
  for (const AnchorEstimate& a : map)
    if (a.range_offset_variance > 0.0) offsets.push_back({a.id, a.range_offset, a.range_offset_variance});
  return carry_offsets(std::move(offsets), dt_s, carry);
}

std::vector<CarriedOffset> carry_offsets(std::vector<CarriedOffset> offsets, double dt_s, const OffsetCarry& carry) {
  const double grown = carry.walk_m_per_sqrt_s * carry.walk_m_per_sqrt_s * std::max(0.0, dt_s);
  for (CarriedOffset& c : offsets) c.variance_m2 = std::max(c.variance_m2 + grown, carry.floor_m * carry.floor_m);
  return offsets;
}

}  // namespace uwb::calibration
