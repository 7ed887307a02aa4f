#include "uwb/bridge/pans_shell_session.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace uwb::bridge {

namespace {

const PansShellSession::Config& checked(const PansShellSession::Config& c) {
  const auto& t = c.timing;
  if (t.listen <= Duration::zero() || t.entry_first <= Duration::zero() || t.entry_max < t.entry_first ||
      t.stream_start <= Duration::zero() || t.stall <= Duration::zero()) {
    throw std::invalid_argument("pans-shell session: timings must be positive (and entry_max >= entry_first)");
  }
  return c;
}

}  // namespace

PansShellSession::PansShellSession(Config config) : config_(checked(config)) {}

void PansShellSession::on_open(TimePoint now) {
  set_connected(true);
  parser_.reset();
  phase_ = Phase::Listening;
  deadline_ = now + config_.timing.listen;
  attempts_ = 0;
  lec_sent_ = 0;
  tlv_seen_ = false;
  tlv_mode_ = false;
  set_detail("");
}

void PansShellSession::on_close(TimePoint) {
  set_connected(false);
  parser_.reset();
  phase_ = Phase::Closed;
}

void PansShellSession::on_bytes(const uint8_t* data, std::size_t size, TimePoint now) {
  if (phase_ == Phase::Closed) return;
  for (const ShellEvent& e : parser_.feed(data, size)) on_event(e, now);
}

void PansShellSession::on_event(const ShellEvent& e, TimePoint now) {
  switch (e.kind) {
    case ShellEvent::Kind::TagUpdate:
      if (phase_ != Phase::Streaming) {
        phase_ = Phase::Streaming;
        attempts_ = 0;
        tlv_mode_ = false;
        set_detail("");
      }
      deadline_ = now + config_.timing.stall;
      deliver(e.update, now);
      return;
    case ShellEvent::Kind::Prompt:
      if (phase_ == Phase::Entering || phase_ == Phase::Listening) {
        tlv_mode_ = false;
        attempts_ = 0;
        write("lec\r");
        lec_sent_ = 1;
        phase_ = Phase::StartingStream;
        deadline_ = now + config_.timing.stream_start;
        set_detail("");
      }
      return;
    case ShellEvent::Kind::TlvModeReply:
      if (phase_ == Phase::Entering) {
        tlv_seen_ = true;
      } else if (phase_ == Phase::StartingStream || phase_ == Phase::Streaming) {
        start_entry(now, "the device answered in TLV mode (rebooted?); re-entering the shell");
      }
      return;
    case ShellEvent::Kind::InfoLine:
    case ShellEvent::Kind::EchoLine:
    case ShellEvent::Kind::TextLine:
      return;
  }
}

void PansShellSession::on_tick(TimePoint now) {
  if (phase_ == Phase::Closed || now < deadline_) return;
  switch (phase_) {
    case Phase::Listening:
      send_entry(now);
      return;
    case Phase::Entering:
      if (tlv_seen_) {
        tlv_mode_ = true;
        set_detail("the device answers 40 01 01 (TLV mode) and gave no prompt; retrying shell entry");
      } else {
        set_detail("no prompt after " + std::to_string(attempts_) + " attempt(s); retrying");
      }
      send_entry(now);
      return;
    case Phase::StartingStream:
      if (lec_sent_ < 2) {
        write("lec\r");
        ++lec_sent_;
        deadline_ = now + config_.timing.stream_start;
        set_detail("no DIST line after lec; sent lec again");
      } else {
        start_entry(now, "no DIST line after lec twice; re-entering the shell");
      }
      return;
    case Phase::Streaming:
      start_entry(now, "no DIST line for " +
                           std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                                              config_.timing.stall).count()) +
                           " ms; re-entering the shell");
      return;
    case Phase::Closed:
      return;
  }
}

void PansShellSession::start_entry(TimePoint now, std::string why) {
  attempts_ = 0;
  set_detail(std::move(why));
  send_entry(now);
}

void PansShellSession::send_entry(TimePoint now) {
  // The first attempt sends two \r; later ones a third first, for a device that sleeps.
  write(attempts_ == 0 ? "\r\r" : "\r\r\r");
  Duration wait = config_.timing.entry_first;
  for (int k = 0; k < attempts_ && wait < config_.timing.entry_max; ++k) wait *= 2;
  wait = std::min(wait, config_.timing.entry_max);
  ++attempts_;
  tlv_seen_ = false;
  phase_ = Phase::Entering;
  deadline_ = now + wait;
}

std::optional<TimePoint> PansShellSession::next_deadline() const {
  if (phase_ == Phase::Closed) return std::nullopt;
  return deadline_;
}

DeviceState PansShellSession::state() const {
  switch (phase_) {
    case Phase::Closed:
    case Phase::Listening:
      return DeviceState::EnteringShell;
    case Phase::Entering:
      return tlv_mode_ ? DeviceState::TlvMode : DeviceState::EnteringShell;
    case Phase::StartingStream:
      return DeviceState::StartingStream;
    case Phase::Streaming:
      return DeviceState::Streaming;
  }
  return DeviceState::EnteringShell;
}

void PansShellSession::deliver(const ShellTagUpdate& u, TimePoint now) {
  ++updates_;
  RangeBatch batch;
  batch.stamp = now;
  batch.position = u.position;
  const RangeKind kind = config_.role == DeviceRole::Tag ? RangeKind::AnchorTag : RangeKind::AnchorAnchor;
  for (const ShellAnchorRange& a : u.anchors) {
    if (auto r = make_range(config_.correction, config_.id, a.anchor_id, kind, a.distance_m, 0.0, 1, 0)) {
      batch.ranges.push_back(*r);
    }
  }
  if (!batch.ranges.empty()) emit(std::move(batch));
}

}  // namespace uwb::bridge
