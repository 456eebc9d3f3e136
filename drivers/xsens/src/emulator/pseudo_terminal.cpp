#include "armap/xsens/emulator/pseudo_terminal.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <system_error>

namespace armap::xsens::emulator {

namespace {
[[noreturn]] void fail(const std::string& what) { throw std::system_error(errno, std::generic_category(), what); }
}  // namespace

PseudoTerminal::PseudoTerminal(const std::string& link_path) : link_path_(link_path) {
  // Descriptors opened here are closed again if the link cannot be made.
  struct Guard {
    PseudoTerminal* self;
    bool armed = true;
    ~Guard() {
      if (!armed) return;
      if (self->slave_holder_ >= 0) ::close(self->slave_holder_);
      if (self->master_ >= 0) ::close(self->master_);
    }
  } guard{this};
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_ < 0) fail("posix_openpt");
  char name[128];
  if (::grantpt(master_) != 0 || ::unlockpt(master_) != 0 || ::ptsname_r(master_, name, sizeof name) != 0) {
    fail("grantpt/unlockpt/ptsname");
  }
  slave_path_ = name;
  ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  slave_holder_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
  if (slave_holder_ < 0) fail("open " + slave_path_);
  termios tio{};
  ::tcgetattr(slave_holder_, &tio);
  ::cfmakeraw(&tio);
  ::tcsetattr(slave_holder_, TCSANOW, &tio);
  make_link();
  guard.armed = false;
}

void PseudoTerminal::make_link() {
  if (::symlink(slave_path_.c_str(), link_path_.c_str()) == 0) return;
  if (errno != EEXIST) fail("symlink " + link_path_);
  // Something is there. Only a link to a pseudo-terminal (left by an emulator that did not exit
  // cleanly) is ours to replace; a file, a folder or any other link belongs to someone else.
  struct stat st {};
  char target[256];
  ssize_t n = -1;
  if (::lstat(link_path_.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    n = ::readlink(link_path_.c_str(), target, sizeof target - 1);
  }
  const std::string old = n > 0 ? std::string(target, static_cast<std::size_t>(n)) : std::string();
  if (old.rfind("/dev/pts/", 0) != 0) {
    errno = EEXIST;
    fail(link_path_ + " exists and is not a link to a pseudo-terminal; refusing to replace it");
  }
  const std::string tmp = link_path_ + ".new." + std::to_string(::getpid());
  if (::symlink(slave_path_.c_str(), tmp.c_str()) != 0) fail("symlink " + tmp);
  if (::rename(tmp.c_str(), link_path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    errno = err;
    fail("rename " + tmp);
  }
}

PseudoTerminal::~PseudoTerminal() {
  // Unplugged: the name goes first (as udev removes it), then the line hangs up.
  struct stat st {};
  if (::lstat(link_path_.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    char target[256];
    const ssize_t n = ::readlink(link_path_.c_str(), target, sizeof target - 1);
    if (n > 0 && std::string(target, static_cast<std::size_t>(n)) == slave_path_) ::unlink(link_path_.c_str());
  }
  if (slave_holder_ >= 0) ::close(slave_holder_);
  if (master_ >= 0) ::close(master_);
}

}  // namespace armap::xsens::emulator
