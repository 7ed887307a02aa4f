#include "uwb/sim/device_port.hpp"

#include <cerrno>

#include <unistd.h>

#include "uwb/sim/port_link.hpp"

namespace uwb::sim {

namespace {
// Output written before any host opened the port is held, up to this many bytes, for the first
// host; output while no host is connected after that is dropped, as on a UART.
constexpr std::size_t kMaxHeld = 4096;
}

DevicePort::DevicePort(std::filesystem::path link, uint64_t seed) : link_(std::move(link)), rng_(seed) {}

DevicePort::~DevicePort() { unplug(); }

void DevicePort::plug() {
  unplug();
  auto pty = std::make_unique<PseudoTerminal>();
  make_port_link(link_, pty->slave_path());
  pty_ = std::move(pty);
  connected_ = false;
  ever_connected_ = false;
  held_.clear();
  truncate_pending_ = 0;
  refresh_connection();
}

void DevicePort::unplug() noexcept {
  if (!pty_) return;
  remove_port_link(link_, pty_->slave_path());
  pty_.reset();
  connected_ = false;
  held_.clear();
}

std::string DevicePort::slave_path() const { return pty_ ? pty_->slave_path() : std::string(); }

int DevicePort::fd() const { return pty_ ? pty_->master() : -1; }

bool DevicePort::refresh_connection() {
  const bool now_connected = pty_ && pty_->host_connected();
  if (now_connected == connected_) return false;
  connected_ = now_connected;
  if (connected_) {
    if (!ever_connected_) {
      ever_connected_ = true;
      const std::string held = std::move(held_);
      held_.clear();
      send(held);
    }
  } else if (pty_) {
    pty_->discard_output();  // what the host left unread is gone with it
  }
  return true;
}

std::string DevicePort::read_available() {
  std::string out;
  if (!pty_) return out;
  char buf[1024];
  for (;;) {
    const ssize_t n = ::read(pty_->master(), buf, sizeof buf);
    if (n > 0) {
      out.append(buf, static_cast<std::size_t>(n));
      if (static_cast<std::size_t>(n) < sizeof buf) break;
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    break;  // EAGAIN (nothing more) or EIO (the host closed it)
  }
  return out;
}

void DevicePort::send(std::string_view bytes) {
  if (!pty_ || bytes.empty()) return;
  if (!connected_) {
    if (!ever_connected_ && held_.size() + bytes.size() <= kMaxHeld) {
      held_.append(bytes.data(), bytes.size());
    } else {
      dropped_ += bytes.size();
    }
    return;
  }
  std::size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t n = ::write(pty_->master(), bytes.data() + off, bytes.size() - off);
    if (n > 0) {
      off += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    dropped_ += bytes.size() - off;  // the host is not reading (buffer full) or went away
    return;
  }
}

void DevicePort::write(std::string_view bytes) { send(bytes); }

void DevicePort::write_record(std::string_view body, std::string_view terminator) {
  if (truncate_pending_ > 0 && !body.empty()) {
    --truncate_pending_;
    // Keep a random prefix of at most three quarters of the body: the rest was lost on the wire.
    std::uniform_int_distribution<std::size_t> keep(0, body.size() * 3 / 4);
    body = body.substr(0, keep(rng_));
  }
  std::string record(body);
  record.append(terminator.data(), terminator.size());
  send(record);
}

void DevicePort::inject_garbage(std::size_t bytes) {
  std::string junk(bytes, '\0');
  std::uniform_int_distribution<int> byte(0, 255);
  for (char& c : junk) c = static_cast<char>(byte(rng_));
  send(junk);
}

}  // namespace uwb::sim
