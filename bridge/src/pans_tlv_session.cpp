#include "uwb/bridge/pans_tlv_session.hpp"

#include <stdexcept>
#include <string_view>

namespace uwb::bridge {

namespace {

constexpr std::string_view kShellPrompt = "dwm> ";

const PansTlvSession::Config& checked(const PansTlvSession::Config& c) {
  if (c.poll_period <= Duration::zero() || c.idle_gap <= Duration::zero() ||
      c.reply_timeout <= Duration::zero() || c.missed_before_report < 1) {
    throw std::invalid_argument("pans-tlv session: durations must be positive and missed_before_report >= 1");
  }
  return c;
}

}  // namespace

PansTlvSession::PansTlvSession(Config config) : config_(checked(config)) {}

void PansTlvSession::on_open(TimePoint now) {
  set_connected(true);
  parser_.idle();  // forget any half reply of the previous connection
  open_ = true;
  outstanding_ = false;
  missed_ = 0;
  quit_sent_ = false;
  tail_.clear();
  set_detail("");
  next_poll_ = now;
  send_request(now);
}

void PansTlvSession::on_close(TimePoint) {
  set_connected(false);
  parser_.idle();
  open_ = false;
  outstanding_ = false;
}

void PansTlvSession::send_request(TimePoint now) {
  if (parser_.mid_frame()) {
    for (const TlvReply& r : parser_.idle()) on_reply(r, now);
  }
  const auto req = encode_loc_get();
  write(std::string_view(reinterpret_cast<const char*>(req.data()), req.size()));
  ++requests_;
  outstanding_ = true;
  sent_at_ = now;
  // A fixed schedule: wake-up latency does not add up (unless we fell more than a period behind).
  next_poll_ += config_.poll_period;
  if (next_poll_ <= now) next_poll_ = now + config_.poll_period;
}

void PansTlvSession::on_bytes(const uint8_t* data, std::size_t size, TimePoint now) {
  if (!open_) return;
  last_rx_ = now;
  for (const TlvReply& r : parser_.feed(data, size)) on_reply(r, now);

  // A prompt in the stream: the device is in its shell, where TLV requests mean nothing.
  for (std::size_t i = 0; i < size; ++i) {
    tail_.push_back(static_cast<char>(data[i]));
    if (tail_.size() > kShellPrompt.size()) tail_.erase(0, 1);
    if (tail_ == kShellPrompt && (!quit_sent_ || now - last_quit_ >= std::chrono::seconds(1))) {
      write("quit\r");
      quit_sent_ = true;
      last_quit_ = now;
      set_detail("the device was in shell mode; sent quit");
    }
  }
}

void PansTlvSession::on_tick(TimePoint now) {
  if (!open_) return;
  if (parser_.mid_frame() && now - last_rx_ >= config_.idle_gap) {
    for (const TlvReply& r : parser_.idle()) on_reply(r, now);
  }
  if (now < next_poll_) return;
  if (outstanding_) {
    if (now - sent_at_ < config_.reply_timeout) {
      while (next_poll_ <= now) next_poll_ += config_.poll_period;  // keep the cadence, skip a beat
      return;
    }
    ++missed_total_;
    if (++missed_ == config_.missed_before_report) {
      set_detail("no reply to dwm_loc_get (" + std::to_string(missed_) + " requests in a row)");
    }
  }
  send_request(now);
}

std::optional<TimePoint> PansTlvSession::next_deadline() const {
  if (!open_) return std::nullopt;
  if (parser_.mid_frame()) {
    const TimePoint idle_at = last_rx_ + config_.idle_gap;
    return idle_at < next_poll_ ? idle_at : next_poll_;
  }
  return next_poll_;
}

DeviceState PansTlvSession::state() const { return DeviceState::Polling; }

void PansTlvSession::on_reply(const TlvReply& reply, TimePoint now) {
  outstanding_ = false;
  missed_ = 0;
  if (reply.error != 0) {
    set_detail("the device answered error " + std::to_string(reply.error) + " (" +
               tlv_error_text(reply.error) + ")");
    return;
  }
  set_detail("");  // answering: whatever was wrong before is over

  RangeBatch batch;
  batch.stamp = now;
  if (reply.position) {
    const auto& p = *reply.position;
    batch.position = ReportedPosition{p.x_mm / 1000.0, p.y_mm / 1000.0, p.z_mm / 1000.0,
                                      static_cast<uint8_t>(p.quality > 100 ? 100 : p.quality)};
  }
  if (reply.tag_ranges) {
    for (const TlvTagRange& t : *reply.tag_ranges) {
      if (auto r = make_range(config_.correction, config_.id, t.anchor_addr, RangeKind::AnchorTag,
                              t.distance_mm / 1000.0, 0.0, 1, t.distance_quality)) {
        batch.ranges.push_back(*r);
      }
    }
  }
  if (reply.anchor_ranges) {
    for (const TlvAnchorRange& a : *reply.anchor_ranges) {
      if (auto r = make_range(config_.correction, config_.id, static_cast<uint16_t>(a.addr & 0xFFFF),
                              RangeKind::AnchorAnchor, a.distance_mm / 1000.0, 0.0, 1, a.quality)) {
        batch.ranges.push_back(*r);
      }
    }
  }
  if (!batch.ranges.empty()) emit(std::move(batch));
}

}  // namespace uwb::bridge
