// A serial port (termios): raw mode at the configured baud, 8N1, no flow control, non-blocking,
// opened exclusively (TIOCEXCL plus flock(LOCK_EX|LOCK_NB)): a second opener is refused with
// "<path> is in use by another process". Works on pseudo-terminals, also through a symlink at the
// configured path (open() follows it; path_moved() notices when it is re-pointed).
// Never throws; every failure comes back as a value with a one-line message.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace uwb::bridge {

struct OpenResult {
  enum class Status { Ok, Missing, Busy, Failed };
  Status status = Status::Ok;
  std::string message;  // empty when Ok, e.g. "/dev/ttyACM0: No such file or directory"
  explicit operator bool() const { return status == Status::Ok; }
};

struct IoResult {
  enum class Status {
    Ok,          // `bytes` transferred (> 0)
    WouldBlock,  // nothing now; poll again
    Closed,      // end of file or hang-up (EOF, EIO, ENXIO, ENODEV): the device is gone
    Error,       // another error (message says which)
  };
  Status status = Status::Ok;
  std::size_t bytes = 0;
  std::string message;
};

// True for the rates termios can set (1200 .. 4000000).
bool baud_supported(int baud);

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;

  // Opens and configures `path`; an open port is closed first.
  OpenResult open(const std::string& path, int baud);
  void close();
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }            // for poll(); -1 when closed
  const std::string& path() const { return path_; }

  IoResult read(uint8_t* buffer, std::size_t capacity);
  IoResult write(const uint8_t* data, std::size_t size);

  // True when the path now resolves to a different device than the open one (e.g. the emulator
  // re-pointed its symlink). A path that does not resolve at all gives false: the fd decides.
  bool path_moved() const;

 private:
  int fd_ = -1;
  std::string path_;
  dev_t rdev_ = 0;
};

}  // namespace uwb::bridge
