// libFuzzer target: the three device sessions driven by a fuzzed script of bytes, time steps,
// disconnects and commands. Checks the properties the poll loop relies on: nothing throws, output
// and event queues stay bounded, every emitted range is finite, non-negative and 0..100 in
// quality, and after on_tick(now) the next deadline lies in the future (the loop never spins).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <variant>

#include "fuzz_check.hpp"
#include "uwb/bridge/pans_shell_session.hpp"
#include "uwb/bridge/pans_tlv_session.hpp"
#include "uwb/bridge/tiers_session.hpp"

using namespace uwb::bridge;

namespace {

std::unique_ptr<Session> make(uint8_t which) {
  switch (which % 3) {
    case 0: {
      TiersSession::Config c;
      c.anchor_ids = {1, 2, 3, 4};
      c.correction = RangeCorrection{1.0, -0.36};
      c.round_timeout = std::chrono::seconds(2);
      return std::make_unique<TiersSession>(c);
    }
    case 1: {
      PansShellSession::Config c;
      c.id = 0x1234;
      c.correction = RangeCorrection{1.01, -0.1};
      return std::make_unique<PansShellSession>(c);
    }
    default: {
      PansTlvSession::Config c;
      c.id = 0x4321;
      return std::make_unique<PansTlvSession>(c);
    }
  }
}

void drain(Session& s, bool tiers) {
  UWB_FUZZ_CHECK(s.take_output().size() <= Session::kMaxQueuedOutput);
  const auto events = s.take_events();
  UWB_FUZZ_CHECK(events.size() <= Session::kMaxQueuedEvents);
  for (const auto& e : events) {
    const auto* b = std::get_if<RangeBatch>(&e);
    if (!b) continue;
    UWB_FUZZ_CHECK(tiers ? b->round != 0 : b->round == 0);
    UWB_FUZZ_CHECK(!b->ranges.empty());
    for (const Range& r : b->ranges) {
      UWB_FUZZ_CHECK(std::isfinite(r.distance) && r.distance >= 0.0f);
      UWB_FUZZ_CHECK(std::isfinite(r.stddev) && r.stddev >= 0.0f);
      UWB_FUZZ_CHECK(r.quality <= 100);
      if (tiers) UWB_FUZZ_CHECK(r.initiator != r.responder);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  auto session = make(data[0]);
  const bool tiers = session->protocol() == Protocol::TiersAutocal;
  TimePoint now = TimePoint{} + std::chrono::hours(1);
  bool open = false;

  for (std::size_t i = 1; i < size;) {
    const uint8_t op = data[i++];
    switch (op % 8) {
      case 0:
      case 1:
      case 2: {  // bytes from the device
        std::size_t len = 0;
        if (i < size) {
          const std::size_t want = data[i++] % 64;
          len = std::min(want, size - i);
        }
        session->on_bytes(data + i, len, now);
        i += len;
        break;
      }
      case 3:  // time passes
        now += std::chrono::milliseconds(i < size ? data[i++] * 4 : 1);
        session->on_tick(now);
        break;
      case 4:  // the port goes away or comes back
        if (open) session->on_close(now);
        else session->on_open(now);
        open = !open;
        break;
      case 5:
        session->start_round(now);
        break;
      case 6:
        session->abort_round(now);
        break;
      default:  // jump to the session's own deadline
        if (const auto d = session->next_deadline(); d && *d > now) now = *d;
        session->on_tick(now);
        break;
    }
    if (op % 8 == 3 || op % 8 == 7) {
      const auto d = session->next_deadline();
      UWB_FUZZ_CHECK(!d || *d > now);
    }
    if (!session->connected()) UWB_FUZZ_CHECK(!session->has_output());
    drain(*session, tiers);
  }
  return 0;
}
