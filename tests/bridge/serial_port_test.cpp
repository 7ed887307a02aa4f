#include "uwb/bridge/serial_port.hpp"

#include <gtest/gtest.h>
#include <poll.h>
#include <termios.h>

#include <fstream>

#include "pty_fixture.hpp"

namespace uwb::bridge {
namespace {

using namespace std::chrono_literals;
using test::Pty;
using test::TempDir;

std::string read_port(SerialPort& port, std::chrono::milliseconds timeout, std::size_t want) {
  std::string out;
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (out.size() < want && std::chrono::steady_clock::now() < until) {
    pollfd p{port.fd(), POLLIN, 0};
    ::poll(&p, 1, 10);
    uint8_t buf[256];
    const IoResult r = port.read(buf, sizeof buf);
    if (r.status == IoResult::Status::Ok) out.append(reinterpret_cast<char*>(buf), r.bytes);
    else if (r.status != IoResult::Status::WouldBlock) break;
  }
  return out;
}

TEST(SerialPort, OpensThroughASymlinkInRaw8N1NonBlocking) {
  Pty pty;
  TempDir dir;
  const std::string link = dir.file("ttyACM0");
  test::point_link(link, pty.slave_path());
  SerialPort port;
  const OpenResult r = port.open(link, 115200);
  ASSERT_TRUE(r) << r.message;
  termios t{};
  ASSERT_EQ(::tcgetattr(port.fd(), &t), 0);
  EXPECT_EQ(t.c_lflag & (ICANON | ECHO | ECHONL | ISIG | IEXTEN), 0u);
  EXPECT_EQ(t.c_iflag & (ICRNL | INLCR | IGNCR | IXON | IXOFF | ISTRIP), 0u);
  EXPECT_EQ(t.c_oflag & OPOST, 0u);
  EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(t.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0u);
  EXPECT_NE(t.c_cflag & CLOCAL, 0u);
  EXPECT_EQ(::cfgetospeed(&t), static_cast<speed_t>(B115200));
  EXPECT_EQ(::cfgetispeed(&t), static_cast<speed_t>(B115200));
  EXPECT_NE(::fcntl(port.fd(), F_GETFL) & O_NONBLOCK, 0);

  // Raw: CR, LF, ^C and 0xFF come through untouched, both ways.
  const std::string bytes("\r\n\x03\xff\x00S", 6);
  pty.write(bytes);
  EXPECT_EQ(read_port(port, 1000ms, bytes.size()), bytes);
  const IoResult w = port.write(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  ASSERT_EQ(w.status, IoResult::Status::Ok);
  EXPECT_EQ(w.bytes, bytes.size());
  EXPECT_EQ(pty.read(1000ms, bytes.size()), bytes);

  // Nothing to read: WouldBlock, not a block.
  uint8_t buf[16];
  EXPECT_EQ(port.read(buf, sizeof buf).status, IoResult::Status::WouldBlock);
}

TEST(SerialPort, OtherBaudRates) {
  Pty pty;
  SerialPort port;
  ASSERT_TRUE(port.open(pty.slave_path(), 921600));
  termios t{};
  ASSERT_EQ(::tcgetattr(port.fd(), &t), 0);
  EXPECT_EQ(::cfgetospeed(&t), static_cast<speed_t>(B921600));
  SerialPort other;
  const OpenResult bad = other.open(pty.slave_path(), 12345);
  EXPECT_EQ(bad.status, OpenResult::Status::Failed);
  EXPECT_NE(bad.message.find("baud rate 12345 is not supported"), std::string::npos);
  EXPECT_FALSE(baud_supported(0));
  EXPECT_TRUE(baud_supported(115200));
}

TEST(SerialPort, SecondOpenerIsRefusedClearly) {
  Pty pty;
  TempDir dir;
  const std::string link = dir.file("ttyACM0");
  test::point_link(link, pty.slave_path());
  SerialPort first;
  ASSERT_TRUE(first.open(link, 115200));

  SerialPort second;
  OpenResult r = second.open(link, 115200);
  EXPECT_EQ(r.status, OpenResult::Status::Busy);
  EXPECT_EQ(r.message, link + " is in use by another process");
  EXPECT_FALSE(second.is_open());
  r = second.open(pty.slave_path(), 115200);  // the same device by its own name
  EXPECT_EQ(r.status, OpenResult::Status::Busy);
  EXPECT_EQ(r.message, pty.slave_path() + " is in use by another process");

  first.close();
  EXPECT_TRUE(second.open(link, 115200));
}

TEST(SerialPort, MissingAndDanglingPathsAreMissing) {
  TempDir dir;
  SerialPort port;
  OpenResult r = port.open(dir.file("nothing"), 115200);
  EXPECT_EQ(r.status, OpenResult::Status::Missing);
  EXPECT_EQ(r.message, dir.file("nothing") + ": No such file or directory");
  test::point_link(dir.file("link"), dir.file("gone"));
  r = port.open(dir.file("link"), 115200);
  EXPECT_EQ(r.status, OpenResult::Status::Missing);
}

TEST(SerialPort, ARegularFileIsRefused) {
  TempDir dir;
  const std::string f = dir.file("plain");
  std::ofstream(f) << "x";
  SerialPort port;
  const OpenResult r = port.open(f, 115200);
  EXPECT_EQ(r.status, OpenResult::Status::Failed);
  EXPECT_EQ(r.message, f + " is not a terminal");
}

TEST(SerialPort, HangUpIsDetected) {
  auto pty = std::make_unique<Pty>();
  SerialPort port;
  ASSERT_TRUE(port.open(pty->slave_path(), 115200));
  pty->write("bye");
  EXPECT_EQ(read_port(port, 1000ms, 3), "bye");
  pty.reset();  // the device goes away: master closed
  pollfd p{port.fd(), POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 1000), 1);
  EXPECT_NE(p.revents & POLLHUP, 0);
  uint8_t buf[16];
  const IoResult r = port.read(buf, sizeof buf);
  EXPECT_EQ(r.status, IoResult::Status::Closed);
  EXPECT_FALSE(r.message.empty());
}

TEST(SerialPort, NoticesARepointedLink) {
  Pty a, b;
  TempDir dir;
  const std::string link = dir.file("tty");
  test::point_link(link, a.slave_path());
  SerialPort port;
  ASSERT_TRUE(port.open(link, 115200));
  EXPECT_FALSE(port.path_moved());
  test::point_link(link, b.slave_path());
  EXPECT_TRUE(port.path_moved());
  std::filesystem::remove(link);
  EXPECT_FALSE(port.path_moved());  // missing: the fd decides
}

TEST(SerialPort, ClosedPortReportsClosed) {
  SerialPort port;
  uint8_t buf[4];
  EXPECT_EQ(port.read(buf, 4).status, IoResult::Status::Closed);
  EXPECT_EQ(port.write(buf, 4).status, IoResult::Status::Closed);
  EXPECT_EQ(port.fd(), -1);
}

TEST(SerialPort, MoveTransfersOwnership) {
  Pty pty;
  SerialPort a;
  ASSERT_TRUE(a.open(pty.slave_path(), 115200));
  const int fd = a.fd();
  SerialPort b(std::move(a));
  EXPECT_EQ(b.fd(), fd);
  EXPECT_FALSE(a.is_open());  // NOLINT(bugprone-use-after-move): moved-from state is specified
  SerialPort c;
  c = std::move(b);
  EXPECT_EQ(c.fd(), fd);
}

}  // namespace
}  // namespace uwb::bridge
