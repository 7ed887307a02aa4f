// A device's serial port: a pseudo-terminal behind the deployment's port path, with connection
// tracking (output while no host has the port open is lost, as on a real UART, except the boot
// output before the first connection, which is held) and output-side fault injection.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

#include "uwb/sim/byte_sink.hpp"
#include "uwb/sim/pty.hpp"

namespace uwb::sim {

class DevicePort : public ByteSink {
 public:
  DevicePort(std::filesystem::path link, uint64_t seed);
  ~DevicePort() override;
  DevicePort(const DevicePort&) = delete;
  DevicePort& operator=(const DevicePort&) = delete;

  // New pty, link (re)pointed at it. Throws std::runtime_error / std::system_error.
  void plug();
  // Closes the pty (a host holding it open sees a hang-up) and removes the link.
  void unplug() noexcept;
  bool plugged() const { return pty_ != nullptr; }

  const std::filesystem::path& link() const { return link_; }
  std::string slave_path() const;  // empty when unplugged
  int fd() const;                  // the pty master, -1 when unplugged

  bool connected() const { return connected_; }
  // Re-reads the connection state; returns true when it changed.
  bool refresh_connection();
  // The host's bytes available now (empty when none).
  std::string read_available();

  void write(std::string_view bytes) override;
  void write_record(std::string_view body, std::string_view terminator) override;

  void inject_garbage(std::size_t bytes);
  void truncate_records(int count) { truncate_pending_ += count; }

  std::size_t bytes_dropped() const { return dropped_; }

 private:
  void send(std::string_view bytes);

  std::filesystem::path link_;
  std::unique_ptr<PseudoTerminal> pty_;
  bool connected_ = false;
  bool ever_connected_ = false;  // since the last plug()
  std::string held_;             // boot output waiting for the first connection
  int truncate_pending_ = 0;
  std::size_t dropped_ = 0;
  std::mt19937_64 rng_;
};

}  // namespace uwb::sim
