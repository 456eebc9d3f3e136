// The emulator's --link: a symlink to the pty slave, like udev's /dev/armap-imu. Whatever else is
// at that path (a file, a folder, someone's link) is left alone: the emulator refuses to start.
// Only a stale link to a pseudo-terminal (an emulator that did not exit cleanly) is replaced, and
// only the emulator's own link is removed when it stops.
#include "armap/xsens/emulator/pseudo_terminal.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <system_error>

#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::xsens::emulator {
namespace {

namespace fs = std::filesystem;

std::string refusal(const std::string& link) {
  try {
    PseudoTerminal pty(link);
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code().value(), EEXIST);
    return e.what();
  }
  ADD_FAILURE() << "replaced " << link;
  return "";
}

TEST(PseudoTerminalLink, MadeWhereNothingIsAndRemovedAfterwards) {
  const armap::test::ScratchDir dir("armap_pty_link");
  const std::string link = dir.path("armap-imu");
  {
    PseudoTerminal pty(link);
    ASSERT_TRUE(fs::is_symlink(link));
    EXPECT_EQ(fs::read_symlink(link).string(), pty.slave_path());
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(link)));
}

TEST(PseudoTerminalLink, AFileAtThePathIsNeverReplacedNorDeleted) {
  const armap::test::ScratchDir dir("armap_pty_link");
  const std::string link = dir.path("notes.txt");
  armap::test::write_text(link, "my notes\n");
  EXPECT_NE(refusal(link).find(link + " exists and is not a link to a pseudo-terminal"), std::string::npos);
  ASSERT_TRUE(fs::is_regular_file(fs::symlink_status(link)));
  EXPECT_EQ(armap::test::read_text(link), "my notes\n");
}

TEST(PseudoTerminalLink, AFolderOrAForeignLinkIsLeftAlone) {
  const armap::test::ScratchDir dir("armap_pty_link");
  fs::create_directory(dir.path("folder"));
  refusal(dir.path("folder"));
  EXPECT_TRUE(fs::is_directory(dir.path("folder")));
  armap::test::write_text(dir.path("target"), "data");
  fs::create_symlink(dir.path("target"), dir.path("link"));
  refusal(dir.path("link"));
  EXPECT_EQ(fs::read_symlink(dir.path("link")), dir.path("target"));
  EXPECT_EQ(armap::test::read_text(dir.path("target")), "data");
  EXPECT_FALSE(fs::exists(dir.path("link") + ".new." + std::to_string(::getpid())));
}

TEST(PseudoTerminalLink, AStaleLinkToAPtyIsReplaced) {
  const armap::test::ScratchDir dir("armap_pty_link");
  const std::string link = dir.path("armap-imu");
  fs::create_symlink("/dev/pts/999999", link);  // left by an emulator that was killed
  {
    PseudoTerminal pty(link);
    EXPECT_EQ(fs::read_symlink(link).string(), pty.slave_path());
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(link)));
}

}  // namespace
}  // namespace armap::xsens::emulator
