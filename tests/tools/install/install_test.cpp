// cmake --install into a fresh prefix: the tools land in bin/, the rig file and the scenes in
// share/armap/, and the installed tools find them from any working directory (and after the
// prefix is moved), with no ARMAP_RIG or ARMAP_SCENE_DIR set and no source tree involved.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armap/test/file_bytes.hpp"
#include "../tool_test.hpp"

namespace armap::test {
namespace {

namespace fs = std::filesystem;

// Runs `words` in folder `cwd` with the locating variables unset, as a user's shell would.
CommandResult run_in(const fs::path& cwd, const std::vector<std::string>& words) {
  return run_command("cd " + shell_words({cwd.string()}) + " && env -u ARMAP_RIG -u ARMAP_SCENE_DIR " +
                     shell_words(words));
}

TEST(Install, ToolsRunFromAnywhereWithTheInstalledRigAndScenes) {
  const char* build = std::getenv("ARMAP_BINARY_DIR");
  ASSERT_NE(build, nullptr);
  const ScratchDir dir("armap_install");
  const fs::path prefix = dir.root() / "prefix";
  const CommandResult install = run_command(shell_words({ARMAP_CMAKE_COMMAND, "--install", build, "--prefix", prefix.string()}));
  ASSERT_EQ(install.exit_code, 0) << install.output;

  for (const ToolExe& t : all_tools()) EXPECT_TRUE(fs::is_regular_file(prefix / "bin" / t.name)) << t.name;
  const fs::path share = prefix / "share" / "armap";
  EXPECT_EQ(read_text((share / "rig.yaml").string()), read_text(source_dir() + "/firmware_config/rig.yaml"));
  for (const char* scene : {"office", "campus", "outdoor"}) {
    EXPECT_TRUE(fs::is_regular_file(share / "scenes" / (std::string(scene) + ".yaml"))) << scene;
  }

  const fs::path elsewhere = dir.root() / "elsewhere";
  fs::create_directories(elsewhere);
  const CommandResult sim = run_in(elsewhere, {(prefix / "bin" / "armap-sim").string(), "--scene", "office",
                                               "--duration", "1", "--out", "b", "--no-map", "--quiet"});
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const nlohmann::json manifest = nlohmann::json::parse(read_text((elsewhere / "b" / "manifest.json").string()));
  EXPECT_EQ(manifest["rig_source"], (share / "rig.yaml").string());
  const CommandResult check = run_in(elsewhere, {(prefix / "bin" / "armap-bundle").string(), "check", "b"});
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("OK: 0 errors"), std::string::npos) << check.output;
  // The scenes it lists are the installed ones.
  const CommandResult moon = run_in(elsewhere, {(prefix / "bin" / "armap-sim").string(), "--scene", "moon", "--out", "m"});
  EXPECT_EQ(moon.exit_code, 2);
  EXPECT_NE(moon.output.find("in " + (share / "scenes").string()), std::string::npos) << moon.output;

  // A moved prefix still finds its own data: the tools look beside themselves, not at a path
  // compiled in.
  const fs::path moved = dir.root() / "moved";
  fs::rename(prefix, moved);
  const CommandResult again = run_in(elsewhere, {(moved / "bin" / "armap-sim").string(), "--duration", "1", "--out",
                                                 "c", "--no-map", "--quiet"});
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(nlohmann::json::parse(read_text((elsewhere / "c" / "manifest.json").string()))["rig_source"],
            (moved / "share" / "armap" / "rig.yaml").string());
}

}  // namespace
}  // namespace armap::test
