// Session for a PANS device on its UART shell (`lec` CSV stream).
//
//   open ──listen──▶ entering shell ──prompt──▶ starting stream ──DIST──▶ streaming
//            │  (a device already streaming is taken as it is: `lec` toggles, so it is not sent)
//            └─ no DIST within `listen`: write "\r\r" (later attempts "\r\r\r": the first wakes a
//               sleeping device), wait entry_first, doubling up to entry_max, and retry forever.
//   starting stream: "lec\r" written; no DIST within stream_start → "lec\r" again (the device may
//               have been streaming already and the first one stopped it); then re-enter.
//   streaming:  no DIST line for `stall`, or a 40 01 01 (the device rebooted into TLV mode) →
//               re-enter the shell.
// An entry attempt answered with 40 01 01 and no prompt puts the session in "tlv mode": the device
// speaks TLV and did not take the shell. The session keeps retrying (a real PANS device enters the
// shell on two \r within a second); tlv_mode_detected() tells the bridge, which may instead run a
// PansTlvSession on that port. Every DIST line becomes one RangeBatch (round 0).
#pragma once

#include <cstdint>
#include <optional>

#include "uwb/bridge/device_kind.hpp"
#include "uwb/bridge/pans_shell_parser.hpp"
#include "uwb/bridge/session.hpp"

namespace uwb::bridge {

class PansShellSession final : public Session {
 public:
  struct Timing {
    Duration listen = std::chrono::milliseconds(200);
    Duration entry_first = std::chrono::milliseconds(500);
    Duration entry_max = std::chrono::seconds(4);
    Duration stream_start = std::chrono::milliseconds(1500);
    Duration stall = std::chrono::seconds(2);
  };
  struct Config {
    DeviceRole role = DeviceRole::Tag;  // Tag: anchor-tag ranges; Anchor: anchor-anchor
    uint16_t id = 0;                    // the device entry's id (Range.initiator)
    RangeCorrection correction;
    Timing timing;
  };

  // std::invalid_argument when a timing is not positive.
  explicit PansShellSession(Config config);

  Protocol protocol() const override { return Protocol::PansShell; }
  void on_open(TimePoint now) override;
  void on_close(TimePoint now) override;
  void on_bytes(const uint8_t* data, std::size_t size, TimePoint now) override;
  void on_tick(TimePoint now) override;
  std::optional<TimePoint> next_deadline() const override;
  DeviceState state() const override;
  const ParserStats& parser_stats() const override { return parser_.stats(); }

  // The last entry attempt was answered 40 01 01 without a prompt.
  bool tlv_mode_detected() const { return tlv_mode_; }
  uint64_t updates_delivered() const { return updates_; }

 private:
  enum class Phase { Closed, Listening, Entering, StartingStream, Streaming };

  void on_event(const ShellEvent& e, TimePoint now);
  void send_entry(TimePoint now);
  void start_entry(TimePoint now, std::string why);
  void deliver(const ShellTagUpdate& u, TimePoint now);

  Config config_;
  PansShellParser parser_;
  Phase phase_ = Phase::Closed;
  TimePoint deadline_{};
  int attempts_ = 0;        // entry attempts since the last prompt
  int lec_sent_ = 0;        // "lec\r" writes since the prompt
  bool tlv_seen_ = false;   // a 40 01 01 during the current entry attempt
  bool tlv_mode_ = false;
  uint64_t updates_ = 0;
};

}  // namespace uwb::bridge
