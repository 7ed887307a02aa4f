// Test-side writers of the byte formats of docs/interfaces.md (Serial protocols), written from that text (not
// from the parsers), so the parser tests check the parsers against the contract.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace uwb::bridge::test {

// One matrix cell: mean and SD in centimetres; nullopt = "no measurement" (255 , 255).
struct Cm {
  int mean = 0;
  std::optional<int> sd = 0;
};
using Matrix = std::vector<std::vector<std::optional<Cm>>>;

inline void put_pair(std::string& s, std::optional<int> v) {
  const int msb = v ? *v / 256 : 255;
  const int lsb = v ? *v % 256 : 255;
  s += std::to_string(msb) + " , " + std::to_string(lsb) + " , ";
}

// The firmware's printout: per row "%d , " for every byte, "\r\n " after each row, then "\r\n ".
inline std::string tiers_matrix(const Matrix& m) {
  std::string s;
  for (std::size_t i = 0; i < m.size(); ++i) {
    for (std::size_t j = 0; j < m.size(); ++j) {
      if (i == j) {
        s += "0 , 0 , 0 , 0 , ";
        continue;
      }
      const auto& c = m[i][j];
      put_pair(s, c ? std::optional<int>(c->mean) : std::nullopt);
      put_pair(s, c ? c->sd : std::nullopt);
    }
    s += "\r\n ";
  }
  s += "\r\n ";
  return s;
}

// A full n×n matrix: mean = 100*(i+1) + 10*(j+1) + 200 cm (above 255, so msb is used), SD = i+j+1.
inline Matrix full_matrix(std::size_t n) {
  Matrix m(n, std::vector<std::optional<Cm>>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (i != j) m[i][j] = Cm{static_cast<int>(100 * (i + 1) + 10 * (j + 1) + 200), static_cast<int>(i + j + 1)};
  return m;
}

struct AnchorText {
  uint16_t id;
  double x, y, z, d;
};
struct PosText {
  double x, y, z;
  int qf;
};

inline std::string two_decimals(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

inline std::string hex4(uint16_t id) {
  char b[8];
  std::snprintf(b, sizeof b, "%04X", id);
  return b;
}

// DIST,<n>,AN0,<id4hex>,<x>,<y>,<z>,<dist>,...[,POS,<x>,<y>,<z>,<qf>] + "\r\n"
inline std::string dist_line(const std::vector<AnchorText>& anchors, std::optional<PosText> pos = std::nullopt) {
  std::string s = "DIST," + std::to_string(anchors.size());
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    const auto& a = anchors[i];
    s += ",AN" + std::to_string(i) + "," + hex4(a.id) + "," + two_decimals(a.x) + "," + two_decimals(a.y) + "," +
         two_decimals(a.z) + "," + two_decimals(a.d);
  }
  if (pos) {
    s += ",POS," + two_decimals(pos->x) + "," + two_decimals(pos->y) + "," + two_decimals(pos->z) + "," +
         std::to_string(pos->qf);
  }
  return s + "\r\n";
}

// --- TLV (little-endian) ---
inline void le32(std::vector<uint8_t>& v, uint32_t x) {
  for (int k = 0; k < 4; ++k) v.push_back(static_cast<uint8_t>(x >> (8 * k)));
}
inline void le16(std::vector<uint8_t>& v, uint16_t x) {
  v.push_back(static_cast<uint8_t>(x));
  v.push_back(static_cast<uint8_t>(x >> 8));
}
inline void le64(std::vector<uint8_t>& v, uint64_t x) {
  le32(v, static_cast<uint32_t>(x));
  le32(v, static_cast<uint32_t>(x >> 32));
}

struct TlvPos {
  int32_t x, y, z;
  uint8_t qf;
};
struct TlvTagEntry {
  uint16_t addr;
  uint32_t dist_mm;
  uint8_t qf;
  TlvPos pos;
};
struct TlvAnchorEntry {
  uint64_t addr;
  uint32_t dist_mm;
  uint8_t qf;
};

inline void put_pos(std::vector<uint8_t>& v, const TlvPos& p) {
  le32(v, static_cast<uint32_t>(p.x));
  le32(v, static_cast<uint32_t>(p.y));
  le32(v, static_cast<uint32_t>(p.z));
  v.push_back(p.qf);
}

// 40 01 00, 41 0D pos, 49 len cnt entries...
inline std::vector<uint8_t> tlv_tag_reply(const TlvPos& own, const std::vector<TlvTagEntry>& entries) {
  std::vector<uint8_t> v{0x40, 0x01, 0x00, 0x41, 0x0D};
  put_pos(v, own);
  v.push_back(0x49);
  v.push_back(static_cast<uint8_t>(1 + 20 * entries.size()));
  v.push_back(static_cast<uint8_t>(entries.size()));
  for (const auto& e : entries) {
    le16(v, e.addr);
    le32(v, e.dist_mm);
    v.push_back(e.qf);
    put_pos(v, e.pos);
  }
  return v;
}

// 40 01 00, 41 0D pos, 48 len cnt entries...
inline std::vector<uint8_t> tlv_anchor_reply(const TlvPos& own, const std::vector<TlvAnchorEntry>& entries) {
  std::vector<uint8_t> v{0x40, 0x01, 0x00, 0x41, 0x0D};
  put_pos(v, own);
  v.push_back(0x48);
  v.push_back(static_cast<uint8_t>(1 + 13 * entries.size()));
  v.push_back(static_cast<uint8_t>(entries.size()));
  for (const auto& e : entries) {
    le64(v, e.addr);
    le32(v, e.dist_mm);
    v.push_back(e.qf);
  }
  return v;
}

inline const uint8_t* bytes(const std::string& s) { return reinterpret_cast<const uint8_t*>(s.data()); }

}  // namespace uwb::bridge::test
