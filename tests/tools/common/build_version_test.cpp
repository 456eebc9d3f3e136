// cmake/write_build_version.cmake, which every build runs: the describe of the checkout and its
// dirty state, a fallback outside git, and a rewrite only when the text changes (so an unchanged
// checkout recompiles nothing and a new commit is picked up by the next build).
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "armap/test/file_bytes.hpp"
#include "armap/test/run_command.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::test {
namespace {

namespace fs = std::filesystem;

// Runs the script for `source` into `out` and returns the generated text.
std::string generate(const fs::path& source, const fs::path& out, const std::string& git = "git") {
  const CommandResult r = run_command(std::string(ARMAP_CMAKE_COMMAND) + " -DSOURCE_DIR=" + source.string() +
                                      " -DOUTPUT=" + out.string() + " -DVERSION=1.2.3 -DGIT_EXECUTABLE=" + git +
                                      " -P " + ARMAP_WRITE_BUILD_VERSION);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return read_text(out.string());
}

TEST(BuildVersion, OutsideGitTheVersionSaysSo) {
  const ScratchDir dir("armap_build_version");
  const std::string text = generate(dir.root(), dir.root() / "v.cpp");
  EXPECT_NE(text.find("project_version() { return \"1.2.3\"; }"), std::string::npos) << text;
  EXPECT_NE(text.find("git_describe() { return \"\"; }"), std::string::npos) << text;
  EXPECT_NE(text.find("git_dirty() { return false; }"), std::string::npos) << text;
  // No git program at all: the same fallback.
  EXPECT_EQ(generate(dir.root(), dir.root() / "w.cpp", ""), text);
}

TEST(BuildVersion, FollowsCommitsAndEditsAndRewritesOnlyOnChange) {
  if (!have_tool("git")) GTEST_SKIP() << "git not installed";
  const ScratchDir dir("armap_build_version");
  const fs::path repo = dir.root() / "repo";
  fs::create_directories(repo);
  const std::string g = "git -C " + repo.string() + " -c user.name=t -c user.email=t@t ";
  std::ofstream(repo / "a.txt") << "one\n";
  ASSERT_EQ(run_command(g + "init -q && " + g + "add a.txt && " + g + "commit -q -m one").exit_code, 0);
  const std::string first = run_command(g + "rev-parse --short=7 HEAD", false).output.substr(0, 7);
  const fs::path out = dir.root() / "v.cpp";
  std::string text = generate(repo, out);
  EXPECT_NE(text.find("git_describe() { return \"" + first + "\"; }"), std::string::npos) << text;
  EXPECT_NE(text.find("git_dirty() { return false; }"), std::string::npos) << text;

  // Unchanged: the file is not rewritten (its time stays), so nothing recompiles.
  const auto written = fs::last_write_time(out);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  generate(repo, out);
  EXPECT_EQ(fs::last_write_time(out), written);

  std::ofstream(repo / "a.txt") << "two\n";  // an edit to a tracked file
  text = generate(repo, out);
  EXPECT_NE(text.find("git_describe() { return \"" + first + "\"; }"), std::string::npos) << text;
  EXPECT_NE(text.find("git_dirty() { return true; }"), std::string::npos) << text;

  ASSERT_EQ(run_command(g + "commit -q -am two").exit_code, 0);  // a new HEAD
  const std::string second = run_command(g + "rev-parse --short=7 HEAD", false).output.substr(0, 7);
  ASSERT_NE(second, first);
  text = generate(repo, out);
  EXPECT_NE(text.find("git_describe() { return \"" + second + "\"; }"), std::string::npos) << text;
  EXPECT_NE(text.find("git_dirty() { return false; }"), std::string::npos) << text;

  ASSERT_EQ(run_command(g + "tag -a v9.0 -m v9.0").exit_code, 0);  // a release tag: describe names it
  EXPECT_NE(generate(repo, out).find("git_describe() { return \"v9.0\"; }"), std::string::npos);
}

}  // namespace
}  // namespace armap::test
