#include "uwb/calibration/map_frame.hpp"

#include "frame_model.hpp"

#include <stdexcept>

namespace uwb::calibration {

std::vector<Eigen::Vector3d> to_map_frame(const std::vector<AnchorSpec>& anchors,
                                          const std::vector<Eigen::Vector3d>& positions, int dimensions) {
  if (dimensions != 2 && dimensions != 3) throw std::invalid_argument("to_map_frame: dimensions must be 2 or 3");
  if (positions.size() != anchors.size())
    throw std::invalid_argument("to_map_frame: " + std::to_string(positions.size()) + " positions for " +
                                std::to_string(anchors.size()) + " anchors");
  if (anchors.size() < static_cast<std::size_t>(dimensions + 1))
    throw std::invalid_argument("to_map_frame: a " + std::to_string(dimensions) + "-D frame needs at least " +
                                std::to_string(dimensions + 1) + " anchors");
  for (const auto& p : positions)
    if (!p.allFinite()) throw std::invalid_argument("to_map_frame: non-finite position");
  detail::FrameModel frame;
  std::string reason;
  if (!detail::build_frame(anchors, dimensions, frame, reason)) throw std::invalid_argument("to_map_frame: " + reason);
  std::vector<Eigen::Vector3d> out = positions;
  // In 2-D the frame keeps each anchor's own z (align_to_frame would replace it by the spec's height).
  detail::align_to_frame(frame, anchors, out, nullptr);
  if (dimensions == 2)
    for (std::size_t i = 0; i < out.size(); ++i) out[i].z() = positions[i].z();
  return out;
}

std::vector<Eigen::Vector3d> to_gauge_frame(const std::vector<Eigen::Vector3d>& positions, int dimensions) {
  std::vector<AnchorSpec> anchors(positions.size());
  for (std::size_t i = 0; i < anchors.size(); ++i) anchors[i].id = static_cast<std::uint16_t>(i);
  return to_map_frame(anchors, positions, dimensions);
}

}  // namespace uwb::calibration
