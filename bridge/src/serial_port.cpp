#include "uwb/bridge/serial_port.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace uwb::bridge {

namespace {

struct BaudEntry {
  int baud;
  speed_t speed;
};

constexpr BaudEntry kBauds[] = {
    {1200, B1200},       {2400, B2400},       {4800, B4800},       {9600, B9600},
    {19200, B19200},     {38400, B38400},     {57600, B57600},     {115200, B115200},
    {230400, B230400},   {460800, B460800},   {500000, B500000},   {576000, B576000},
    {921600, B921600},   {1000000, B1000000}, {1152000, B1152000}, {1500000, B1500000},
    {2000000, B2000000}, {2500000, B2500000}, {3000000, B3000000}, {3500000, B3500000},
    {4000000, B4000000},
};

bool speed_for(int baud, speed_t& out) {
  for (const auto& e : kBauds) {
    if (e.baud == baud) {
      out = e.speed;
      return true;
    }
  }
  return false;
}

std::string errno_text(int e) { return std::strerror(e); }

OpenResult failure(OpenResult::Status s, std::string message) { return OpenResult{s, std::move(message)}; }

bool gone(int e) { return e == EIO || e == ENXIO || e == ENODEV || e == EBADF || e == EPIPE; }

}  // namespace

bool baud_supported(int baud) {
  speed_t s;
  return speed_for(baud, s);
}

SerialPort::~SerialPort() { close(); }

SerialPort::SerialPort(SerialPort&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), path_(std::move(other.path_)), rdev_(other.rdev_) {}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
    rdev_ = other.rdev_;
  }
  return *this;
}

OpenResult SerialPort::open(const std::string& path, int baud) {
  close();
  speed_t speed;
  if (!speed_for(baud, speed)) {
    return failure(OpenResult::Status::Failed, path + ": baud rate " + std::to_string(baud) + " is not supported");
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    if (e == ENOENT || e == ENOTDIR || e == ENXIO || e == ENODEV) {
      return failure(OpenResult::Status::Missing, path + ": " + errno_text(e));
    }
    if (e == EBUSY) return failure(OpenResult::Status::Busy, path + " is in use by another process");
    return failure(OpenResult::Status::Failed, path + ": " + errno_text(e));
  }
  auto fail_closing = [fd](OpenResult::Status s, std::string message) {
    ::close(fd);
    return failure(s, std::move(message));
  };
  if (!::isatty(fd)) return fail_closing(OpenResult::Status::Failed, path + " is not a terminal");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    if (e == EWOULDBLOCK) return fail_closing(OpenResult::Status::Busy, path + " is in use by another process");
    return fail_closing(OpenResult::Status::Failed, path + ": flock: " + errno_text(e));
  }
  if (::ioctl(fd, TIOCEXCL) != 0) {
    return fail_closing(OpenResult::Status::Failed, path + ": TIOCEXCL: " + errno_text(errno));
  }

  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) return fail_closing(OpenResult::Status::Failed, path + ": tcgetattr: " + errno_text(errno));
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  tio.c_cflag |= CS8 | CREAD | CLOCAL;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  // VMIN 1: with O_NONBLOCK an empty read is EAGAIN, so a read of 0 bytes means hang-up
  // (with VMIN 0 and VTIME 0 the tty layer returns 0 for "no data" and EOF alike).
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 || ::tcsetattr(fd, TCSANOW, &tio) != 0) {
    return fail_closing(OpenResult::Status::Failed, path + ": cannot set " + std::to_string(baud) +
                                                         " 8N1 raw: " + errno_text(errno));
  }
  ::tcflush(fd, TCIFLUSH);  // bytes from before we were listening are stale

  struct stat st{};
  rdev_ = ::fstat(fd, &st) == 0 ? st.st_rdev : 0;
  fd_ = fd;
  path_ = path;
  return OpenResult{};
}

void SerialPort::close() {
  if (fd_ < 0) return;
  ::ioctl(fd_, TIOCNXCL);
  ::close(fd_);  // also releases the flock
  fd_ = -1;
}

IoResult SerialPort::read(uint8_t* buffer, std::size_t capacity) {
  if (fd_ < 0) return IoResult{IoResult::Status::Closed, 0, "port not open"};
  const ssize_t n = ::read(fd_, buffer, capacity);
  if (n > 0) return IoResult{IoResult::Status::Ok, static_cast<std::size_t>(n), {}};
  if (n == 0) return IoResult{IoResult::Status::Closed, 0, path_ + ": end of file (device hung up)"};
  const int e = errno;
  if (e == EAGAIN || e == EWOULDBLOCK || e == EINTR) return IoResult{IoResult::Status::WouldBlock, 0, {}};
  if (gone(e)) return IoResult{IoResult::Status::Closed, 0, path_ + ": " + errno_text(e) + " (device gone)"};
  return IoResult{IoResult::Status::Error, 0, path_ + ": read: " + errno_text(e)};
}

IoResult SerialPort::write(const uint8_t* data, std::size_t size) {
  if (fd_ < 0) return IoResult{IoResult::Status::Closed, 0, "port not open"};
  if (size == 0) return IoResult{IoResult::Status::Ok, 0, {}};
  const ssize_t n = ::write(fd_, data, size);
  if (n > 0) return IoResult{IoResult::Status::Ok, static_cast<std::size_t>(n), {}};
  const int e = n == 0 ? EAGAIN : errno;
  if (e == EAGAIN || e == EWOULDBLOCK || e == EINTR) return IoResult{IoResult::Status::WouldBlock, 0, {}};
  if (gone(e)) return IoResult{IoResult::Status::Closed, 0, path_ + ": " + errno_text(e) + " (device gone)"};
  return IoResult{IoResult::Status::Error, 0, path_ + ": write: " + errno_text(e)};
}

bool SerialPort::path_moved() const {
  if (fd_ < 0) return false;
  struct stat st{};
  if (::stat(path_.c_str(), &st) != 0) return false;
  return st.st_rdev != rdev_;
}

}  // namespace uwb::bridge
