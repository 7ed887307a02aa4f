// A pseudo-terminal standing in for a DWM1001's USB serial port.
#pragma once

#include <string>

namespace uwb::sim {

class PseudoTerminal {
 public:
  // Opens a master (non-blocking, close-on-exec) and puts the slave in raw mode at 115200 baud,
  // so nothing is echoed back before the host configures it. Throws std::system_error.
  PseudoTerminal();
  ~PseudoTerminal();
  PseudoTerminal(PseudoTerminal&& other) noexcept;
  PseudoTerminal& operator=(PseudoTerminal&& other) noexcept;
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  int master() const { return master_; }
  const std::string& slave_path() const { return slave_; }
  // True while a host has the slave open (the master does not see a hang-up).
  bool host_connected() const;
  // Drops output the host has not read yet.
  void discard_output() const;

 private:
  void close_master() noexcept;
  int master_ = -1;
  std::string slave_;
};

}  // namespace uwb::sim
