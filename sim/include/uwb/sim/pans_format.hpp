// What the Decawave PANS firmware puts on the UART: shell stream lines (lec, les, lep) and the
// binary TLV replies of the generic API (docs/interfaces.md, Serial protocols; docs/devices.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace uwb::sim {

// One anchor in a tag's update: its id, its position as the tag's PANS knows it, the distance.
struct PansAnchorRange {
  uint16_t id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double distance = 0.0;  // metres
};

// The position PANS computes for a tag, with its quality factor 0..100.
struct PansFix {
  bool valid = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  uint8_t quality = 0;
};

// An anchor's neighbour in dwm_loc_get on an anchor node.
struct PansNeighbour {
  uint64_t address = 0;
  double distance = 0.0;  // metres
  uint8_t quality = 100;
};

// "022E": a 16-bit id as 4 upper-case hex digits.
std::string format_id4(uint16_t id);
// "3.44": metres with two decimals, never "-0.00".
std::string format_metres(double m);

// DIST,<n>,AN0,<id>,<x>,<y>,<z>,<dist>,...[,POS,<x>,<y>,<z>,<qf>]   (no line terminator)
std::string format_lec(const std::vector<PansAnchorRange>& ranges, const PansFix& fix);
// 022E[7.94,8.03,0.00]=3.38 9280[7.95,0.00,0.00]=5.49 le_us=<us> est[6.97,5.17,-1.77,53]
std::string format_les(const std::vector<PansAnchorRange>& ranges, const PansFix& fix, int le_us);
// POS,7.10,5.24,-2.03,53
std::string format_lep(const PansFix& fix);

// The TLV API (little-endian; positions int32 millimetres).
inline constexpr uint8_t kTlvStatus = 0x40;
inline constexpr uint8_t kTlvPosition = 0x41;
inline constexpr uint8_t kTlvAnchorDistances = 0x48;
inline constexpr uint8_t kTlvTagDistances = 0x49;
inline constexpr uint8_t kTlvRequestPosGet = 0x02;
inline constexpr uint8_t kTlvRequestLocGet = 0x0C;
inline constexpr uint8_t kTlvRequestReset = 0x14;
inline constexpr uint8_t kTlvOk = 0;
inline constexpr uint8_t kTlvErrUnknown = 1;  // unknown command or broken TLV
inline constexpr std::size_t kTlvMaxTagDistances = 12;     // 1 + 12 * 20 bytes fit a 255-byte value
inline constexpr std::size_t kTlvMaxAnchorDistances = 19;  // 1 + 19 * 13 bytes

std::string tlv_status(uint8_t err);                                  // 40 01 err
std::string tlv_position(const Eigen::Vector3d& p, uint8_t quality);  // 41 0D x y z qf
// 49 len cnt + cnt x (addr u16, dist u32 mm, qf u8, x,y,z int32 mm, qf u8); at most 12 ranges.
std::string tlv_tag_distances(const std::vector<PansAnchorRange>& ranges);
// 48 len cnt + cnt x (addr u64, dist u32 mm, qf u8); at most 19 neighbours.
std::string tlv_anchor_distances(const std::vector<PansNeighbour>& neighbours);

}  // namespace uwb::sim
