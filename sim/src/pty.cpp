#include "uwb/sim/pty.hpp"

#include <cerrno>
#include <cstdlib>
#include <system_error>

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

namespace uwb::sim {

namespace {
[[noreturn]] void fail(const char* what) { throw std::system_error(errno, std::generic_category(), what); }
}  // namespace

PseudoTerminal::PseudoTerminal() {
  master_ = ::open("/dev/ptmx", O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (master_ < 0) fail("open /dev/ptmx");
  if (::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
    const int e = errno;
    close_master();
    throw std::system_error(e, std::generic_category(), "grantpt/unlockpt");
  }
  char name[128];
  if (::ptsname_r(master_, name, sizeof name) != 0) {
    const int e = errno;
    close_master();
    throw std::system_error(e, std::generic_category(), "ptsname");
  }
  slave_ = name;
  // Raw mode now, so nothing we write is echoed back or cooked before the host sets the port up.
  // Closing our slave descriptor leaves the master in the hung-up state until a host opens it.
  const int s = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (s < 0) {
    const int e = errno;
    close_master();
    throw std::system_error(e, std::generic_category(), "open pty slave");
  }
  termios t{};
  if (::tcgetattr(s, &t) == 0) {
    ::cfmakeraw(&t);
    ::cfsetispeed(&t, B115200);
    ::cfsetospeed(&t, B115200);
    t.c_cflag |= CLOCAL | CREAD;
    ::tcsetattr(s, TCSANOW, &t);
  }
  ::close(s);
}

PseudoTerminal::~PseudoTerminal() { close_master(); }

PseudoTerminal::PseudoTerminal(PseudoTerminal&& other) noexcept
    : master_(other.master_), slave_(std::move(other.slave_)) {
  other.master_ = -1;
}

PseudoTerminal& PseudoTerminal::operator=(PseudoTerminal&& other) noexcept {
  if (this != &other) {
    close_master();
    master_ = other.master_;
    slave_ = std::move(other.slave_);
    other.master_ = -1;
  }
  return *this;
}

void PseudoTerminal::close_master() noexcept {
  if (master_ >= 0) ::close(master_);
  master_ = -1;
}

bool PseudoTerminal::host_connected() const {
  if (master_ < 0) return false;
  pollfd p{master_, POLLIN, 0};
  if (::poll(&p, 1, 0) < 0) return false;
  return (p.revents & POLLHUP) == 0;
}

void PseudoTerminal::discard_output() const {
  if (master_ >= 0) ::tcflush(master_, TCOFLUSH);
}

}  // namespace uwb::sim
