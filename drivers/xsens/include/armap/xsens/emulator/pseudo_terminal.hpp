// A pseudo-terminal standing in for the MTi-3's UART: the emulator owns the master; the host
// opens the slave through a symlink (like udev's /dev/armap-imu -> /dev/ttyUSB0).
#pragma once

#include <string>

namespace armap::xsens::emulator {

class PseudoTerminal {
 public:
  // posix_openpt + grantpt + unlockpt; the master is non-blocking. The slave is put in raw mode
  // and one slave descriptor is held open, so the line discipline never echoes or edits bytes and
  // the master never sees a hangup while no host is attached. Then `link_path` is made to point
  // at the slave. Something already at `link_path` is replaced (atomically) only if it is a link
  // to a pseudo-terminal, a stale one of an emulator that did not exit cleanly; anything else (a
  // file, a folder, another link) is left alone and std::system_error(EEXIST) thrown. The
  // destructor removes the link only while it still points at this slave.
  explicit PseudoTerminal(const std::string& link_path);
  ~PseudoTerminal();
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  int master_fd() const { return master_; }
  const std::string& slave_path() const { return slave_path_; }
  const std::string& link_path() const { return link_path_; }

 private:
  void make_link();

  int master_ = -1;
  int slave_holder_ = -1;
  std::string slave_path_;
  std::string link_path_;
};

}  // namespace armap::xsens::emulator
