#include "uwb/bridge/device_runner.hpp"

#include <poll.h>

#include <algorithm>
#include <stdexcept>

namespace uwb::bridge {

namespace {
constexpr std::size_t kReadChunk = 4096;  // bytes per read(); a poll reads up to kMaxReadsPerPoll chunks
constexpr int kMaxReadsPerPoll = 16;  // then yield to the other devices
constexpr Duration kPathCheckPeriod = std::chrono::seconds(1);
}  // namespace

DeviceRunner::DeviceRunner(PortSettings port, std::unique_ptr<Session> session, ReopenBackoff backoff)
    : settings_(std::move(port)), session_(std::move(session)), backoff_(backoff), next_delay_(backoff.initial) {
  if (!session_) throw std::invalid_argument("device runner: no session");
  if (settings_.path.empty()) throw std::invalid_argument("device runner: empty port path");
  if (!baud_supported(settings_.baud)) {
    throw std::invalid_argument(settings_.path + ": baud rate " + std::to_string(settings_.baud) + " is not supported");
  }
  if (backoff_.initial <= Duration::zero() || backoff_.max < backoff_.initial) {
    throw std::invalid_argument("device runner: reopen backoff must be positive with max >= initial");
  }
}

short DeviceRunner::poll_events() const {
  if (!port_.is_open()) return 0;
  return static_cast<short>(POLLIN | (out_.empty() && !session_->has_output() ? 0 : POLLOUT));
}

std::optional<TimePoint> DeviceRunner::next_deadline() const {
  std::optional<TimePoint> d = session_->next_deadline();
  const TimePoint own = port_.is_open() ? check_at_ : reopen_at_;
  if (!d || own < *d) d = own;
  return d;
}

void DeviceRunner::on_poll(short revents, TimePoint now) {
  if (!port_.is_open() || revents == 0) return;
  if (revents & POLLNVAL) {
    lose(now, settings_.path + ": descriptor invalid");
    collect();
    return;
  }
  if (revents & (POLLIN | POLLHUP | POLLERR)) {
    uint8_t buf[kReadChunk];
    bool drained = false;
    for (int k = 0; k < kMaxReadsPerPoll; ++k) {
      const IoResult r = port_.read(buf, sizeof buf);
      if (r.status == IoResult::Status::Ok) {
        bytes_read_ += r.bytes;
        session_->on_bytes(buf, r.bytes, now);
        continue;
      }
      if (r.status == IoResult::Status::WouldBlock) {
        drained = true;
        break;
      }
      lose(now, r.message);
      collect();
      return;
    }
    if (drained && (revents & (POLLHUP | POLLERR))) {
      lose(now, settings_.path + ": device hung up");
      collect();
      return;
    }
  }
  flush(now);
  collect();
}

void DeviceRunner::on_tick(TimePoint now) {
  if (!port_.is_open()) {
    if (now >= reopen_at_) try_open(now);
    if (!port_.is_open()) session_->on_tick(now);
  } else {
    session_->on_tick(now);
    if (now >= check_at_) {
      check_at_ = now + kPathCheckPeriod;
      if (port_.path_moved()) lose(now, settings_.path + " now names another device; reopening");
    }
  }
  if (port_.is_open()) flush(now);
  collect();
}

StartResult DeviceRunner::start_round(TimePoint now) {
  const StartResult r = session_->start_round(now);
  if (port_.is_open()) flush(now);
  collect();
  return r;
}

bool DeviceRunner::abort_round(TimePoint now) {
  const bool r = session_->abort_round(now);
  collect();
  return r;
}

void DeviceRunner::replace_session(std::unique_ptr<Session> session, TimePoint now) {
  if (!session) throw std::invalid_argument("device runner: no session");
  const bool open = port_.is_open();
  if (open) {
    flush(now);
    session_->on_close(now);
  }
  for (DeviceEvent& e : session_->take_events()) push(std::move(e));
  session_ = std::move(session);
  out_.clear();
  if (open) {
    session_->on_open(now);
    flush(now);
  }
  collect();
}

void DeviceRunner::try_open(TimePoint now) {
  const OpenResult r = port_.open(settings_.path, settings_.baud);
  if (!r) {
    port_state_ = r.status == OpenResult::Status::Missing ? DeviceState::Missing : DeviceState::Error;
    port_detail_ = r.message;
    reopen_at_ = now + next_delay_;
    next_delay_ = std::min(next_delay_ * 2, backoff_.max);
    return;
  }
  ++opens_;
  next_delay_ = backoff_.initial;
  check_at_ = now + kPathCheckPeriod;
  out_.clear();
  session_->on_open(now);
}

void DeviceRunner::lose(TimePoint now, std::string reason) {
  port_.close();
  out_.clear();
  session_->on_close(now);
  port_state_ = DeviceState::Missing;
  port_detail_ = std::move(reason);
  reopen_at_ = now + backoff_.initial;
  next_delay_ = std::min(backoff_.initial * 2, backoff_.max);
}

void DeviceRunner::flush(TimePoint now) {
  out_ += session_->take_output();
  while (!out_.empty() && port_.is_open()) {
    const IoResult r = port_.write(reinterpret_cast<const uint8_t*>(out_.data()), out_.size());
    if (r.status == IoResult::Status::Ok) {
      bytes_written_ += r.bytes;
      out_.erase(0, r.bytes);
    } else if (r.status == IoResult::Status::WouldBlock) {
      return;
    } else {
      lose(now, r.message);
      return;
    }
  }
}

void DeviceRunner::push(DeviceEvent e) {
  if (events_.size() >= kMaxQueuedEvents) events_.erase(events_.begin());
  events_.push_back(std::move(e));
}

void DeviceRunner::collect() {
  for (DeviceEvent& e : session_->take_events()) push(std::move(e));
  const bool open = port_.is_open();
  const DeviceState state = open ? session_->state() : port_state_;
  const std::string& detail = open ? session_->detail() : port_detail_;
  if (!reported_once_ || state != reported_state_ || detail != reported_detail_) {
    reported_once_ = true;
    reported_state_ = state;
    reported_detail_ = detail;
    push(status());
  }
}

std::vector<DeviceEvent> DeviceRunner::take_events() {
  std::vector<DeviceEvent> out;
  out.swap(events_);
  return out;
}

DeviceStatus DeviceRunner::status() const {
  DeviceStatus s;
  s.port = settings_.path;
  const bool open = port_.is_open();
  s.state = open ? session_->state() : port_state_;
  s.detail = open ? session_->detail() : port_detail_;
  s.parser = session_->parser_stats();
  s.ranges_rejected = session_->ranges_rejected();
  s.opens = opens_;
  s.bytes_read = bytes_read_;
  s.bytes_written = bytes_written_;
  return s;
}

}  // namespace uwb::bridge
