// The serial transport on a real pseudo-terminal: raw termios, exclusive open, hangup.
#include <gtest/gtest.h>

#include <termios.h>
#include <unistd.h>

#include <fstream>

#include "armap/xsens/emulator/pseudo_terminal.hpp"
#include "armap/xsens/serial_port.hpp"
#include "session_harness.hpp"

namespace armap::xsens {
namespace {

using testing::TempDir;

TEST(SerialPort, OpensRawAt115200AndMovesBytesBothWays) {
  TempDir dir;
  emulator::PseudoTerminal pty((dir.root() / "armap-imu").string());
  std::string error;
  auto port = SerialPort::open(pty.link_path(), 115200, error);
  ASSERT_TRUE(port) << error;
  termios tio{};
  ASSERT_EQ(::tcgetattr(port->fd(), &tio), 0);
  EXPECT_EQ(::cfgetospeed(&tio), static_cast<speed_t>(B115200));
  EXPECT_EQ(tio.c_lflag & (ICANON | ECHO | ISIG), 0u);
  EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(tio.c_cc[VMIN], 0);

  const std::uint8_t out[] = {0xFA, 0xFF, 0x30, 0x00, 0xD1, 0x0A, 0x0D, 0x03};  // bytes a cooked tty would edit
  ASSERT_TRUE(port->write_all(out, std::chrono::milliseconds(100), error)) << error;
  std::uint8_t got[16];
  ssize_t n = 0;
  for (int i = 0; i < 100 && n <= 0; ++i) {
    n = ::read(pty.master_fd(), got, sizeof got);
    if (n <= 0) ::usleep(1000);
  }
  ASSERT_EQ(n, 8);
  EXPECT_TRUE(std::equal(out, out + 8, got));

  ASSERT_EQ(::write(pty.master_fd(), out, sizeof out), 8);
  std::uint8_t in[16];
  ReadResult r;
  for (int i = 0; i < 100 && r.status != ReadStatus::kData; ++i) {
    r = port->read_some(in);
    if (r.status != ReadStatus::kData) ::usleep(1000);
  }
  ASSERT_EQ(r.status, ReadStatus::kData);
  EXPECT_EQ(r.bytes, 8u);
  EXPECT_TRUE(port->path_refers_to_open_device());
}

TEST(SerialPort, SecondOpenIsRefusedWhileTheFirstHoldsIt) {
  TempDir dir;
  emulator::PseudoTerminal pty((dir.root() / "armap-imu").string());
  std::string error;
  auto first = SerialPort::open(pty.link_path(), 115200, error);
  ASSERT_TRUE(first) << error;
  auto second = SerialPort::open(pty.link_path(), 115200, error);
  EXPECT_FALSE(second);
  EXPECT_NE(error.find("already in use"), std::string::npos) << error;
  first->close();
  EXPECT_TRUE(SerialPort::open(pty.link_path(), 115200, error)) << error;
}

TEST(SerialPort, ClearErrorsForMissingPathsNonTtysAndOddBauds) {
  TempDir dir;
  std::string error;
  EXPECT_FALSE(SerialPort::open((dir.root() / "nothing").string(), 115200, error));
  EXPECT_NE(error.find("No such file or directory"), std::string::npos) << error;
  const auto file = (dir.root() / "plain").string();
  std::ofstream(file) << "x";
  EXPECT_FALSE(SerialPort::open(file, 115200, error));
  EXPECT_NE(error.find("not a tty"), std::string::npos) << error;
  EXPECT_FALSE(SerialPort::open(file, 123456, error));
  EXPECT_NE(error.find("baud rate 123456"), std::string::npos) << error;
}

TEST(SerialPort, ClosingTheMasterIsAHangupAndTheNameGoes) {
  TempDir dir;
  auto pty = std::make_unique<emulator::PseudoTerminal>((dir.root() / "armap-imu").string());
  std::string error;
  auto port = SerialPort::open(pty->link_path(), 115200, error);
  ASSERT_TRUE(port) << error;
  pty.reset();
  std::uint8_t buf[8];
  EXPECT_EQ(port->read_some(buf).status, ReadStatus::kHangup);
  EXPECT_FALSE(port->path_refers_to_open_device());
}

}  // namespace
}  // namespace armap::xsens
