// libFuzzer target: the PANS shell parser. The input is fed whole, one byte at a time and in
// pseudo-random chunks; all three must give the same events and counters. Every tag update must
// be consistent (quality <= 100), memory bounded by the line cap.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_check.hpp"
#include "uwb/bridge/pans_shell_parser.hpp"

using uwb::bridge::PansShellParser;
using uwb::bridge::ShellEvent;

namespace {

bool same(const std::vector<ShellEvent>& a, const std::vector<ShellEvent>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto& x = a[k];
    const auto& y = b[k];
    if (x.kind != y.kind || x.text != y.text) return false;
    if (x.update.anchors.size() != y.update.anchors.size()) return false;
    for (std::size_t i = 0; i < x.update.anchors.size(); ++i) {
      const auto& p = x.update.anchors[i];
      const auto& q = y.update.anchors[i];
      if (p.anchor_id != q.anchor_id || p.x != q.x || p.y != q.y || p.z != q.z || p.distance_m != q.distance_m) {
        return false;
      }
    }
    if (x.update.position.has_value() != y.update.position.has_value()) return false;
    if (x.update.position && (x.update.position->x != y.update.position->x ||
                              x.update.position->quality != y.update.position->quality)) {
      return false;
    }
  }
  return true;
}

void check_event(const ShellEvent& e) {
  if (e.kind != ShellEvent::Kind::TagUpdate) {
    UWB_FUZZ_CHECK(e.text.size() <= PansShellParser::kMaxLine);
    return;
  }
  for (const auto& a : e.update.anchors) {
    UWB_FUZZ_CHECK(std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z) && std::isfinite(a.distance_m));
  }
  if (e.update.position) UWB_FUZZ_CHECK(e.update.position->quality <= 100);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  PansShellParser whole;
  const auto a = whole.feed(data, size);

  PansShellParser single;
  std::vector<ShellEvent> b;
  for (std::size_t i = 0; i < size; ++i) {
    auto r = single.feed(data + i, 1);
    b.insert(b.end(), r.begin(), r.end());
    UWB_FUZZ_CHECK(single.buffered_bytes() <= PansShellParser::kMaxLine + 1);
  }

  PansShellParser chunked;
  std::vector<ShellEvent> c;
  uwb::bridge::fuzz::Chunker chunks(uwb::bridge::fuzz::seed_of(data, size), 61);
  for (std::size_t i = 0; i < size;) {
    const std::size_t k = std::min(size - i, chunks.next());
    auto r = chunked.feed(data + i, k);
    c.insert(c.end(), r.begin(), r.end());
    i += k;
  }

  UWB_FUZZ_CHECK(same(a, b));
  UWB_FUZZ_CHECK(same(a, c));
  const auto& s = whole.stats();
  UWB_FUZZ_CHECK(s.bytes == size && s.bytes_dropped <= size);
  UWB_FUZZ_CHECK(s.lines_dropped == single.stats().lines_dropped && s.lines_dropped == chunked.stats().lines_dropped);
  UWB_FUZZ_CHECK(s.bytes_dropped == single.stats().bytes_dropped && s.bytes_dropped == chunked.stats().bytes_dropped);
  std::size_t updates = 0;
  for (const auto& e : a) {
    check_event(e);
    updates += e.kind == ShellEvent::Kind::TagUpdate;
  }
  UWB_FUZZ_CHECK(updates == s.frames_ok);
  return 0;
}
