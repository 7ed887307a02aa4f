// A device session: the protocol state machine of one device, pure. Inputs are the bytes read from
// the port and a monotonic time; outputs are bytes to write (take_output()) and events
// (take_events()). The DeviceRunner owns the port and calls:
//   on_open(now)          the port was (re)opened: re-initialise the device
//   on_bytes(data, now)   bytes arrived
//   on_tick(now)          time passed; call at next_deadline() at the latest
//   on_close(now)         the port was lost
// Sessions never block and never throw on device input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "uwb/bridge/clock.hpp"
#include "uwb/bridge/device_kind.hpp"
#include "uwb/bridge/device_status.hpp"
#include "uwb/bridge/parser_stats.hpp"
#include "uwb/bridge/range.hpp"

namespace uwb::bridge {

// A requested calibration round that will not come: timed out, aborted, or the device was lost.
struct RoundFailure {
  TimePoint stamp{};
  std::string reason;  // e.g. "no matrix within 10 s"
};

// Sessions emit RangeBatch and RoundFailure; the DeviceRunner adds DeviceStatus whenever the
// state or detail of its device changes.
using DeviceEvent = std::variant<RangeBatch, RoundFailure, DeviceStatus>;

enum class StartResult {
  Started,       // the request went to the device
  Held,          // the device is (re)connecting: the request goes out when it is back in time
  Busy,          // a round is already being waited for
  NotSupported,  // this protocol has no rounds (pans-shell, pans-tlv)
};
const char* to_string(StartResult r);

class Session {
 public:
  static constexpr std::size_t kMaxQueuedEvents = 1024;  // oldest dropped beyond (events_dropped())
  static constexpr std::size_t kMaxQueuedOutput = 4096;  // bytes; beyond, writes are refused

  virtual ~Session() = default;
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  virtual Protocol protocol() const = 0;
  virtual void on_open(TimePoint now) = 0;
  virtual void on_close(TimePoint now) = 0;
  virtual void on_bytes(const uint8_t* data, std::size_t size, TimePoint now) = 0;
  // Called while the port is closed too (a session keeps its own timers, e.g. a held START).
  virtual void on_tick(TimePoint now) = 0;
  // The next time on_tick() must be called; nullopt = only when bytes arrive.
  virtual std::optional<TimePoint> next_deadline() const = 0;

  // A calibration round (tiers-autocal only; the others return NotSupported / false).
  virtual StartResult start_round(TimePoint now);
  // Stops waiting for the round; true if one was being waited for.
  virtual bool abort_round(TimePoint now);

  virtual DeviceState state() const = 0;
  virtual const ParserStats& parser_stats() const = 0;
  // Why the session is in its state, or the last problem seen; may be empty.
  const std::string& detail() const { return detail_; }
  bool connected() const { return connected_; }
  uint64_t ranges_rejected() const { return ranges_rejected_; }
  uint64_t events_dropped() const { return events_dropped_; }

  // Bytes the device must be sent, in order; the caller writes them (all of them, in order).
  std::string take_output();
  bool has_output() const { return !output_.empty(); }
  std::vector<DeviceEvent> take_events();

 protected:
  Session() = default;
  void write(std::string_view bytes);
  void emit(DeviceEvent e);
  void set_detail(std::string d) { detail_ = std::move(d); }
  void set_connected(bool c);
  // A Range with the correction applied, or nullopt (counted) when it comes out negative/non-finite.
  std::optional<Range> make_range(const RangeCorrection& c, uint16_t initiator, uint16_t responder,
                                  RangeKind kind, double raw_m, double raw_sd_m, uint16_t samples,
                                  uint8_t quality);

 private:
  std::string output_;
  std::deque<DeviceEvent> events_;
  std::string detail_;
  bool connected_ = false;
  uint64_t ranges_rejected_ = 0;
  uint64_t events_dropped_ = 0;
};

}  // namespace uwb::bridge
