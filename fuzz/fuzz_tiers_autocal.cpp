// libFuzzer target: the tiers-autocal matrix parser. The first byte picks N (1..8); the rest is
// fed three ways (whole, one byte at a time, in pseudo-random chunks), which must give the same
// rounds and counters. Every round must be well-formed; memory must stay bounded.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_check.hpp"
#include "uwb/bridge/tiers_parser.hpp"

using uwb::bridge::TiersParser;
using uwb::bridge::TiersRound;

namespace {

bool same(const std::vector<TiersRound>& a, const std::vector<TiersRound>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].n != b[k].n || a[k].cells.size() != b[k].cells.size()) return false;
    for (std::size_t c = 0; c < a[k].cells.size(); ++c) {
      const auto& x = a[k].cells[c];
      const auto& y = b[k].cells[c];
      if (x.has_value() != y.has_value()) return false;
      if (x && (x->distance_cm != y->distance_cm || x->sd_cm != y->sd_cm)) return false;
    }
  }
  return true;
}

bool same_stats(const uwb::bridge::ParserStats& a, const uwb::bridge::ParserStats& b) {
  return a.bytes == b.bytes && a.bytes_dropped == b.bytes_dropped && a.lines == b.lines &&
         a.lines_ignored == b.lines_ignored && a.lines_dropped == b.lines_dropped &&
         a.frames_ok == b.frames_ok && a.frames_dropped == b.frames_dropped;
}

void check_round(const TiersRound& r, std::size_t n) {
  UWB_FUZZ_CHECK(r.n == n);
  UWB_FUZZ_CHECK(r.cells.size() == n * n);
  for (std::size_t i = 0; i < n; ++i) UWB_FUZZ_CHECK(!r.at(i, i).has_value());
  for (const auto& c : r.cells) {
    if (c) UWB_FUZZ_CHECK(c->distance_cm != 65535);  // 255 , 255 is "missing", never a value
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t n = 1 + data[0] % 8;
  const uint8_t* body = data + 1;
  const std::size_t len = size - 1;

  TiersParser whole(n);
  const auto a = whole.feed(body, len);

  TiersParser single(n);
  std::vector<TiersRound> b;
  for (std::size_t i = 0; i < len; ++i) {
    auto r = single.feed(body + i, 1);
    b.insert(b.end(), r.begin(), r.end());
    UWB_FUZZ_CHECK(single.buffered_bytes() <= 1025);
  }

  TiersParser chunked(n);
  std::vector<TiersRound> c;
  uwb::bridge::fuzz::Chunker chunks(uwb::bridge::fuzz::seed_of(data, size), 97);
  for (std::size_t i = 0; i < len;) {
    const std::size_t k = std::min(len - i, chunks.next());
    auto r = chunked.feed(body + i, k);
    c.insert(c.end(), r.begin(), r.end());
    i += k;
  }

  UWB_FUZZ_CHECK(same(a, b));
  UWB_FUZZ_CHECK(same(a, c));
  UWB_FUZZ_CHECK(same_stats(whole.stats(), single.stats()));
  UWB_FUZZ_CHECK(same_stats(whole.stats(), chunked.stats()));
  UWB_FUZZ_CHECK(whole.stats().frames_ok == a.size());
  UWB_FUZZ_CHECK(whole.stats().bytes == len);
  UWB_FUZZ_CHECK(whole.stats().bytes_dropped <= len);
  for (const auto& r : a) check_round(r, n);

  whole.reset();
  UWB_FUZZ_CHECK(whole.buffered_bytes() == 0);
  return 0;
}
