#include "uwb/sim/pans_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace uwb::sim {

std::string format_id4(uint16_t id) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04X", static_cast<unsigned>(id));
  return buf;
}

std::string format_metres(double m) {
  char buf[32];
  const double r = std::round(m * 100.0) / 100.0;
  std::snprintf(buf, sizeof buf, "%.2f", r == 0.0 ? 0.0 : r);  // no "-0.00"
  return buf;
}

namespace {
std::string xyz(const Eigen::Vector3d& p, char sep) {
  return format_metres(p.x()) + sep + format_metres(p.y()) + sep + format_metres(p.z());
}
}  // namespace

std::string format_lec(const std::vector<PansAnchorRange>& ranges, const PansFix& fix) {
  std::string s = "DIST," + std::to_string(ranges.size());
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    s += ",AN" + std::to_string(i) + "," + format_id4(ranges[i].id) + "," +
         xyz(ranges[i].position, ',') + "," + format_metres(ranges[i].distance);
  }
  if (fix.valid) s += ",POS," + xyz(fix.position, ',') + "," + std::to_string(fix.quality);
  return s;
}

std::string format_les(const std::vector<PansAnchorRange>& ranges, const PansFix& fix, int le_us) {
  std::string s;
  for (const PansAnchorRange& r : ranges) {
    s += format_id4(r.id) + "[" + xyz(r.position, ',') + "]=" + format_metres(r.distance) + " ";
  }
  s += "le_us=" + std::to_string(le_us);
  if (fix.valid) s += " est[" + xyz(fix.position, ',') + "," + std::to_string(fix.quality) + "]";
  return s;
}

std::string format_lep(const PansFix& fix) {
  return "POS," + xyz(fix.position, ',') + "," + std::to_string(fix.quality);
}

namespace {
void put_u8(std::string& s, uint8_t v) { s.push_back(static_cast<char>(v)); }
void put_le(std::string& s, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) put_u8(s, static_cast<uint8_t>((v >> (8 * i)) & 0xFF));
}
int32_t to_mm(double m) {
  const double mm = std::round(m * 1000.0);
  return static_cast<int32_t>(std::clamp(mm, -2147483648.0, 2147483647.0));
}
uint32_t to_mm_unsigned(double m) {
  const double mm = std::round(m * 1000.0);
  return static_cast<uint32_t>(std::clamp(mm, 0.0, 4294967295.0));
}
void put_position(std::string& s, const Eigen::Vector3d& p) {
  for (int a = 0; a < 3; ++a) put_le(s, static_cast<uint32_t>(to_mm(p[a])), 4);
}
}  // namespace

std::string tlv_status(uint8_t err) {
  std::string s;
  put_u8(s, kTlvStatus);
  put_u8(s, 1);
  put_u8(s, err);
  return s;
}

std::string tlv_position(const Eigen::Vector3d& p, uint8_t quality) {
  std::string s;
  put_u8(s, kTlvPosition);
  put_u8(s, 13);
  put_position(s, p);
  put_u8(s, quality);
  return s;
}

std::string tlv_tag_distances(const std::vector<PansAnchorRange>& ranges) {
  const std::size_t n = std::min(ranges.size(), kTlvMaxTagDistances);
  std::string s;
  put_u8(s, kTlvTagDistances);
  put_u8(s, static_cast<uint8_t>(1 + 20 * n));
  put_u8(s, static_cast<uint8_t>(n));
  for (std::size_t i = 0; i < n; ++i) {
    put_le(s, ranges[i].id, 2);
    put_le(s, to_mm_unsigned(ranges[i].distance), 4);
    put_u8(s, 100);
    put_position(s, ranges[i].position);
    put_u8(s, 100);
  }
  return s;
}

std::string tlv_anchor_distances(const std::vector<PansNeighbour>& neighbours) {
  const std::size_t n = std::min(neighbours.size(), kTlvMaxAnchorDistances);
  std::string s;
  put_u8(s, kTlvAnchorDistances);
  put_u8(s, static_cast<uint8_t>(1 + 13 * n));
  put_u8(s, static_cast<uint8_t>(n));
  for (std::size_t i = 0; i < n; ++i) {
    put_le(s, neighbours[i].address, 8);
    put_le(s, to_mm_unsigned(neighbours[i].distance), 4);
    put_u8(s, neighbours[i].quality);
  }
  return s;
}

}  // namespace uwb::sim
