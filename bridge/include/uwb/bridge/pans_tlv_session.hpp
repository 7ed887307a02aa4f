// Session for a PANS device on its generic TLV API: dwm_loc_get (`0C 00`) every poll_period
// (10 Hz), one request in flight at a time (a request unanswered for reply_timeout counts as
// missed and the next one goes out). A reply ends on UART idle: when bytes of an unfinished reply
// are held and none arrived for idle_gap, the parser is told. Each reply with ranges becomes one
// RangeBatch (round 0): TLV 0x49 (a tag) gives anchor-tag ranges, 0x48 (an anchor) anchor-anchor
// ranges; the initiator is the device entry's id, the responder the low 16 bits of the address;
// Range.quality is the entry's quality factor, the batch's position the 0x41 TLV.
// A device found in shell mode (its `dwm> ` prompt in the stream) is sent `quit\r`, at most once a
// second, to bring it back to TLV mode.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "uwb/bridge/device_kind.hpp"
#include "uwb/bridge/pans_tlv_parser.hpp"
#include "uwb/bridge/session.hpp"

namespace uwb::bridge {

class PansTlvSession final : public Session {
 public:
  struct Config {
    uint16_t id = 0;  // the device entry's id (Range.initiator)
    RangeCorrection correction;
    Duration poll_period = std::chrono::milliseconds(100);
    Duration idle_gap = std::chrono::milliseconds(10);    // > USB packet gaps, << poll_period
    Duration reply_timeout = std::chrono::milliseconds(500);
    int missed_before_report = 10;                         // consecutive misses → "no reply" detail
  };

  // std::invalid_argument when a duration is not positive or missed_before_report < 1.
  explicit PansTlvSession(Config config);

  Protocol protocol() const override { return Protocol::PansTlv; }
  void on_open(TimePoint now) override;
  void on_close(TimePoint now) override;
  void on_bytes(const uint8_t* data, std::size_t size, TimePoint now) override;
  void on_tick(TimePoint now) override;
  std::optional<TimePoint> next_deadline() const override;
  DeviceState state() const override;
  const ParserStats& parser_stats() const override { return parser_.stats(); }

  uint64_t requests_sent() const { return requests_; }
  uint64_t replies_missed() const { return missed_total_; }

 private:
  void on_reply(const TlvReply& reply, TimePoint now);
  void send_request(TimePoint now);

  Config config_;
  PansTlvParser parser_;
  bool open_ = false;
  bool outstanding_ = false;
  TimePoint sent_at_{};
  TimePoint next_poll_{};
  TimePoint last_rx_{};
  TimePoint last_quit_{};
  bool quit_sent_ = false;
  std::string tail_;  // the last bytes seen, to spot a shell prompt
  int missed_ = 0;
  uint64_t missed_total_ = 0;
  uint64_t requests_ = 0;
};

}  // namespace uwb::bridge
