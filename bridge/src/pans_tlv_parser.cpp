#include "uwb/bridge/pans_tlv_parser.hpp"

namespace uwb::bridge {

namespace {

constexpr uint8_t kTypeStatus = 0x40;
constexpr uint8_t kTypePosition = 0x41;
constexpr uint8_t kTypeAnchorRanges = 0x48;
constexpr uint8_t kTypeTagRanges = 0x49;
constexpr std::size_t kTagEntry = 20;
constexpr std::size_t kAnchorEntry = 13;

uint32_t u32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}
int32_t i32(const uint8_t* p) { return static_cast<int32_t>(u32(p)); }
uint16_t u16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | p[1] << 8); }
uint64_t u64(const uint8_t* p) { return static_cast<uint64_t>(u32(p)) | static_cast<uint64_t>(u32(p + 4)) << 32; }

TlvPosition position_at(const uint8_t* p) { return TlvPosition{i32(p), i32(p + 4), i32(p + 8), p[12]}; }

}  // namespace

std::array<uint8_t, 2> encode_loc_get() { return {0x0C, 0x00}; }

const char* tlv_error_text(uint8_t error) {
  switch (error) {
    case 0: return "ok";
    case 1: return "unknown command or broken TLV";
    case 2: return "internal error";
    case 3: return "invalid parameter";
    case 4: return "busy";
    case 5: return "operation not permitted";
    default: return "unknown error";
  }
}

std::vector<TlvReply> PansTlvParser::feed(const uint8_t* data, std::size_t size) {
  std::vector<TlvReply> out;
  stats_.bytes += size;
  for (std::size_t k = 0; k < size; ++k) on_byte(data[k], out);
  return out;
}

std::vector<TlvReply> PansTlvParser::idle() {
  std::vector<TlvReply> out;
  if (header_len_ > 0) {
    stats_.bytes_dropped += header_len_;
    header_len_ = 0;
  }
  if (in_reply_) {
    if (tlv_.empty()) finish_reply(out);
    else drop_reply();
  }
  return out;
}

void PansTlvParser::on_byte(uint8_t b, std::vector<TlvReply>& out) {
  if (!in_reply_) {
    on_header_byte(b, out);
    return;
  }
  if (tlv_.empty() && b == kTypeStatus) {  // the next reply begins: this one is complete
    finish_reply(out);
    on_header_byte(b, out);
    return;
  }
  if (++reply_bytes_ > kMaxReply) {
    drop_reply();  // over-long: its bytes, this one included, are counted as dropped
    return;
  }
  tlv_.push_back(b);
  if (tlv_.size() >= 2 && tlv_.size() == 2 + static_cast<std::size_t>(tlv_[1])) {
    if (!on_tlv_complete(out)) drop_reply();
    tlv_.clear();
  }
}

void PansTlvParser::on_header_byte(uint8_t b, std::vector<TlvReply>& out) {
  switch (header_len_) {
    case 0:
      if (b == kTypeStatus) header_[header_len_++] = b;
      else ++stats_.bytes_dropped;
      return;
    case 1:
      if (b == 0x01) {
        header_[header_len_++] = b;
        return;
      }
      ++stats_.bytes_dropped;  // the 0x40 was garbage; b may start a header
      header_len_ = 0;
      on_header_byte(b, out);
      return;
    default:
      header_len_ = 0;
      if (b > kMaxErrorCode) {  // "40 01" followed by no error code: garbage; b may start a header
        stats_.bytes_dropped += 2;
        on_header_byte(b, out);
        return;
      }
      reply_ = TlvReply{};
      reply_.error = b;
      reply_bytes_ = 3;
      tlv_.clear();
      in_reply_ = true;
      if (b != 0) finish_reply(out);  // an error reply has nothing after the status
      return;
  }
}

bool PansTlvParser::on_tlv_complete(std::vector<TlvReply>& out) {
  const uint8_t type = tlv_[0];
  const std::size_t len = tlv_[1];
  const uint8_t* v = tlv_.data() + 2;
  switch (type) {
    case kTypePosition:
      if (len != 13 || reply_.position) return false;
      reply_.position = position_at(v);
      return true;
    case kTypeTagRanges: {
      if (len < 1 || len != 1 + kTagEntry * v[0] || reply_.tag_ranges || reply_.anchor_ranges) return false;
      std::vector<TlvTagRange> ranges(v[0]);
      for (std::size_t i = 0; i < ranges.size(); ++i) {
        const uint8_t* e = v + 1 + kTagEntry * i;
        ranges[i] = TlvTagRange{u16(e), u32(e + 2), e[6], position_at(e + 7)};
      }
      reply_.tag_ranges = std::move(ranges);
      finish_reply(out);
      return true;
    }
    case kTypeAnchorRanges: {
      if (len < 1 || len != 1 + kAnchorEntry * v[0] || reply_.tag_ranges || reply_.anchor_ranges) return false;
      std::vector<TlvAnchorRange> ranges(v[0]);
      for (std::size_t i = 0; i < ranges.size(); ++i) {
        const uint8_t* e = v + 1 + kAnchorEntry * i;
        ranges[i] = TlvAnchorRange{u64(e), u32(e + 8), e[12]};
      }
      reply_.anchor_ranges = std::move(ranges);
      finish_reply(out);
      return true;
    }
    default:
      return true;  // another TLV: skipped by its length
  }
}

void PansTlvParser::finish_reply(std::vector<TlvReply>& out) {
  ++stats_.frames_ok;
  out.push_back(std::move(reply_));
  reply_ = TlvReply{};
  in_reply_ = false;
  reply_bytes_ = 0;
  tlv_.clear();
}

void PansTlvParser::drop_reply() {
  ++stats_.frames_dropped;
  stats_.bytes_dropped += reply_bytes_;
  reply_ = TlvReply{};
  in_reply_ = false;
  reply_bytes_ = 0;
  tlv_.clear();
}

}  // namespace uwb::bridge
