// Parser and request encoder for the Decawave PANS generic TLV API (docs/interfaces.md, Serial
// protocols; docs/devices.md):
// dwm_loc_get (`0C 00`) is answered `40 01 <err>`, then (err = 0) `41 0D <x,y,z int32 mm LE><qf>`,
// then on a tag `49 <len> <cnt>` + cnt × (addr u16, dist u32 mm, qf u8, x,y,z int32 mm, qf u8),
// on an anchor `48 <len> <cnt>` + cnt × (addr u64, dist u32 mm, qf u8). All little-endian.
//
// A reply is delivered when its 48/49 TLV completes, when the next reply begins (a 0x40 where a
// TLV type is expected), or when the session reports UART idle (idle()). TLV types other than
// 41/48/49 are skipped by their length. Garbage before a reply, a TLV whose length does not match
// its content, a reply cut by idle, and replies over kMaxReply bytes are dropped and counted; the
// parser resynchronises on the next `40 01`. Bytes are processed one at a time.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "uwb/bridge/parser_stats.hpp"

namespace uwb::bridge {

struct TlvPosition {
  int32_t x_mm = 0, y_mm = 0, z_mm = 0;
  uint8_t quality = 0;
};

struct TlvTagRange {  // an entry of TLV 0x49 (on a tag)
  uint16_t anchor_addr = 0;
  uint32_t distance_mm = 0;
  uint8_t distance_quality = 0;
  TlvPosition anchor_position;  // the anchor's position as the tag knows it
};

struct TlvAnchorRange {  // an entry of TLV 0x48 (on an anchor)
  uint64_t addr = 0;
  uint32_t distance_mm = 0;
  uint8_t quality = 0;
};

struct TlvReply {
  uint8_t error = 0;  // 0 ok, 1 unknown command or broken TLV, 2 internal, 3 invalid parameter,
                      // 4 busy, 5 not permitted
  std::optional<TlvPosition> position;                      // TLV 0x41
  std::optional<std::vector<TlvTagRange>> tag_ranges;       // TLV 0x49
  std::optional<std::vector<TlvAnchorRange>> anchor_ranges; // TLV 0x48
};

// The dwm_loc_get request: write it in one write() (a frame ends on UART idle).
std::array<uint8_t, 2> encode_loc_get();
// "unknown command or broken TLV" etc.; "unknown error" for codes above 5.
const char* tlv_error_text(uint8_t error);

class PansTlvParser {
 public:
  static constexpr std::size_t kMaxReply = 512;  // docs/devices.md: frames <= 255 bytes; leave room
  static constexpr uint8_t kMaxErrorCode = 5;

  // Consumes bytes; returns the replies they completed.
  std::vector<TlvReply> feed(const uint8_t* data, std::size_t size);
  // The UART has been idle: a frame ended. Returns a reply that was complete up to here (e.g. one
  // without a 48/49 TLV); a half-received TLV is dropped and counted.
  std::vector<TlvReply> idle();
  // True while bytes of an unfinished reply are held (the session then watches for idle).
  bool mid_frame() const { return header_len_ > 0 || in_reply_; }

  const ParserStats& stats() const { return stats_; }
  std::size_t buffered_bytes() const { return header_len_ + tlv_.size(); }

 private:
  void on_byte(uint8_t b, std::vector<TlvReply>& out);
  void on_header_byte(uint8_t b, std::vector<TlvReply>& out);
  bool on_tlv_complete(std::vector<TlvReply>& out);  // false: malformed
  void finish_reply(std::vector<TlvReply>& out);
  void drop_reply();

  ParserStats stats_;
  std::array<uint8_t, 3> header_{};
  std::size_t header_len_ = 0;
  bool in_reply_ = false;
  std::size_t reply_bytes_ = 0;
  TlvReply reply_;
  std::vector<uint8_t> tlv_;  // the TLV being received: type, len, value
};

}  // namespace uwb::bridge
