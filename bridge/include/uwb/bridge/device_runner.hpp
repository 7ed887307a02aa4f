// DeviceRunner: one device = one SerialPort + one Session, driven from outside by a poll loop so
// that any number of devices share one thread (see PollLoop). It opens the port (a missing or busy
// port is retried with backoff: `initial`, doubling to `max`, so a device that comes back is
// reopened within `max` of its return), moves bytes between port and session, and on a hang-up
// (EOF, EIO, ENXIO, POLLHUP) or a re-pointed port path closes the port, tells the session, and
// starts reopening; the session re-initialises the device on the next open. Never throws or exits
// because of a device. It reports DeviceStatus events when the device's state or detail changes.
//
// Protocol per poll round:  fd()/poll_events() → poll() → on_poll(revents, now) → on_tick(now)
// (on_tick at next_deadline() at the latest, and also when fd() is -1).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uwb/bridge/clock.hpp"
#include "uwb/bridge/device_status.hpp"
#include "uwb/bridge/serial_port.hpp"
#include "uwb/bridge/session.hpp"

namespace uwb::bridge {

struct PortSettings {
  std::string path;
  int baud = 115200;
};

struct ReopenBackoff {
  Duration initial = std::chrono::milliseconds(100);
  Duration max = std::chrono::seconds(1);
};

class DeviceRunner {
 public:
  static constexpr std::size_t kMaxQueuedEvents = 1024;  // oldest dropped beyond

  // std::invalid_argument when session is null, the path is empty, the baud unsupported or the
  // backoff not positive.
  DeviceRunner(PortSettings port, std::unique_ptr<Session> session, ReopenBackoff backoff = {});

  int fd() const { return port_.fd(); }  // -1 while the port is closed
  short poll_events() const;             // POLLIN, plus POLLOUT while output is waiting
  std::optional<TimePoint> next_deadline() const;

  void on_poll(short revents, TimePoint now);
  void on_tick(TimePoint now);

  // Forwarded to the session, output flushed at once.
  StartResult start_round(TimePoint now);
  bool abort_round(TimePoint now);

  // Puts another session on the same port (e.g. a PansTlvSession for a pans-shell device whose
  // session reports tlv_mode_detected()): the old one is closed, the new one opened at once when
  // the port is open. std::invalid_argument when null.
  void replace_session(std::unique_ptr<Session> session, TimePoint now);

  std::vector<DeviceEvent> take_events();
  DeviceStatus status() const;
  Session& session() { return *session_; }
  const Session& session() const { return *session_; }
  const PortSettings& port() const { return settings_; }

 private:
  void try_open(TimePoint now);
  void lose(TimePoint now, std::string reason);
  void flush(TimePoint now);
  void collect();
  void push(DeviceEvent e);

  PortSettings settings_;
  std::unique_ptr<Session> session_;
  ReopenBackoff backoff_;
  SerialPort port_;
  std::string out_;                    // bytes the port did not take yet
  TimePoint reopen_at_{};              // epoch: at once
  Duration next_delay_;
  TimePoint check_at_{};               // next path_moved() check
  DeviceState port_state_ = DeviceState::Opening;
  std::string port_detail_;
  uint64_t opens_ = 0, bytes_read_ = 0, bytes_written_ = 0;
  std::vector<DeviceEvent> events_;
  DeviceState reported_state_ = DeviceState::Opening;
  std::string reported_detail_;
  bool reported_once_ = false;
};

}  // namespace uwb::bridge
