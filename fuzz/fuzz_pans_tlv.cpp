// libFuzzer target: the PANS TLV parser. The input is split into "frames" at every 0xFF 0xFE pair
// (each followed by an idle() call, as the session does on UART idle); each frame is fed whole and,
// in a second parser, in pseudo-random chunks: both must give the same replies and counters.
// Replies must be consistent; memory bounded.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_check.hpp"
#include "uwb/bridge/pans_tlv_parser.hpp"

using uwb::bridge::PansTlvParser;
using uwb::bridge::TlvReply;

namespace {

bool same_pos(const uwb::bridge::TlvPosition& p, const uwb::bridge::TlvPosition& q) {
  return p.x_mm == q.x_mm && p.y_mm == q.y_mm && p.z_mm == q.z_mm && p.quality == q.quality;
}

bool same(const std::vector<TlvReply>& a, const std::vector<TlvReply>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto& x = a[k];
    const auto& y = b[k];
    if (x.error != y.error || x.position.has_value() != y.position.has_value()) return false;
    if (x.position && !same_pos(*x.position, *y.position)) return false;
    if (x.tag_ranges.has_value() != y.tag_ranges.has_value()) return false;
    if (x.anchor_ranges.has_value() != y.anchor_ranges.has_value()) return false;
    if (x.tag_ranges) {
      if (x.tag_ranges->size() != y.tag_ranges->size()) return false;
      for (std::size_t i = 0; i < x.tag_ranges->size(); ++i) {
        const auto& p = (*x.tag_ranges)[i];
        const auto& q = (*y.tag_ranges)[i];
        if (p.anchor_addr != q.anchor_addr || p.distance_mm != q.distance_mm ||
            p.distance_quality != q.distance_quality || !same_pos(p.anchor_position, q.anchor_position)) {
          return false;
        }
      }
    }
    if (x.anchor_ranges) {
      if (x.anchor_ranges->size() != y.anchor_ranges->size()) return false;
      for (std::size_t i = 0; i < x.anchor_ranges->size(); ++i) {
        const auto& p = (*x.anchor_ranges)[i];
        const auto& q = (*y.anchor_ranges)[i];
        if (p.addr != q.addr || p.distance_mm != q.distance_mm || p.quality != q.quality) return false;
      }
    }
  }
  return true;
}

void check_reply(const TlvReply& r) {
  UWB_FUZZ_CHECK(r.error <= PansTlvParser::kMaxErrorCode);
  if (r.error != 0) {
    UWB_FUZZ_CHECK(!r.position && !r.tag_ranges && !r.anchor_ranges);
  }
  UWB_FUZZ_CHECK(!(r.tag_ranges && r.anchor_ranges));
  if (r.tag_ranges) UWB_FUZZ_CHECK(r.tag_ranges->size() <= 12);       // 1 + 20*cnt <= 255
  if (r.anchor_ranges) UWB_FUZZ_CHECK(r.anchor_ranges->size() <= 19);  // 1 + 13*cnt <= 255
}

void append(std::vector<TlvReply>& to, std::vector<TlvReply>&& from) {
  for (auto& r : from) to.push_back(std::move(r));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  PansTlvParser whole, chunked;
  std::vector<TlvReply> a, c;
  uwb::bridge::fuzz::Chunker chunks(uwb::bridge::fuzz::seed_of(data, size), 41);

  std::size_t start = 0;
  for (std::size_t i = 0; i <= size; ++i) {
    const bool marker = i + 1 < size && data[i] == 0xFF && data[i + 1] == 0xFE;
    if (!marker && i != size) continue;
    const uint8_t* frame = data + start;
    const std::size_t len = i - start;
    append(a, whole.feed(frame, len));
    for (std::size_t j = 0; j < len;) {
      const std::size_t k = std::min(len - j, chunks.next());
      append(c, chunked.feed(frame + j, k));
      UWB_FUZZ_CHECK(chunked.buffered_bytes() <= 3 + 257);
      j += k;
    }
    if (marker) {
      append(a, whole.idle());
      append(c, chunked.idle());
      UWB_FUZZ_CHECK(!whole.mid_frame());
      start = i + 2;
      ++i;
    }
  }

  UWB_FUZZ_CHECK(same(a, c));
  const auto& s = whole.stats();
  UWB_FUZZ_CHECK(s.frames_ok == a.size());
  UWB_FUZZ_CHECK(s.frames_ok == chunked.stats().frames_ok && s.frames_dropped == chunked.stats().frames_dropped);
  UWB_FUZZ_CHECK(s.bytes_dropped == chunked.stats().bytes_dropped);
  UWB_FUZZ_CHECK(s.bytes_dropped <= s.bytes);
  for (const auto& r : a) check_reply(r);
  return 0;
}
