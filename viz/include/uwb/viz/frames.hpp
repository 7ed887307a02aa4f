// tf2 frame names (docs/interfaces.md, TF frames and RViz markers). The map frame is the
// deployment's network (every header.frame_id); anchors and tags hang below it.
#pragma once

#include <cstdint>
#include <string>

namespace uwb::viz {

// "site1/anchor_3" for anchor 3 (the id in decimal, as anchors[].id is written).
std::string anchor_frame(const std::string& network, uint16_t anchor_id);
// "site1/tag_1a01" for tag 0x1A01 (four lower-case hex digits, as in /uwb/tags/tag_1a01/pose).
std::string tag_frame(const std::string& network, uint16_t tag);

}  // namespace uwb::viz
