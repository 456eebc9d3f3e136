// armap-mti3-emulator's arguments: garbage sizes are bounded (1e14 bytes per message once ended in
// std::bad_alloc), the pulse rate is finite and in range (NaN once made the loop spin), and a
// good command line runs on a real pty until SIGTERM with exit 0.
#include <string>

#include <gtest/gtest.h>

#include "armap/test/scratch_dir.hpp"
#include "../tool_test.hpp"

namespace armap::test {
namespace {

SplitResult emulator(const ScratchDir& dir, const std::vector<std::string>& args) {
  std::vector<std::string> all = {"--link", dir.path("imu")};
  all.insert(all.end(), args.begin(), args.end());
  return run_tool(ARMAP_MTI3_EMULATOR_EXE, all, dir.path());
}

TEST(EmulatorCli, HugeGarbageIsAUsageError) {
  const ScratchDir dir("armap_emulator_cli");
  SplitResult r = emulator(dir, {"--garbage", "1e14"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--garbage: expected a whole number in decimal digits, got '1e14'"), std::string::npos)
      << r.err;
  r = emulator(dir, {"--garbage=100000000000000"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--garbage: 100000000000000 is out of range: expected 0 .. 65536"), std::string::npos) << r.err;
  r = emulator(dir, {"--garbage", "-5"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
}

TEST(EmulatorCli, RateMustBeFiniteAndInRange) {
  const ScratchDir dir("armap_emulator_cli");
  for (const std::string bad : {"nan", "inf", "-inf"}) {
    const SplitResult r = emulator(dir, {"--rate", bad});
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--rate: " + bad + " is not a finite number"), std::string::npos) << r.err;
  }
  for (const std::string bad : {"0", "-100", "0.01", "1e6"}) {
    const SplitResult r = emulator(dir, {"--rate=" + bad});
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--rate: " + bad + " is out of range: expected 0.1 <= x <= 1000"), std::string::npos)
        << r.err;
  }
}

TEST(EmulatorCli, RunsOnAPtyUntilSigterm) {
  const ScratchDir dir("armap_emulator_cli");
  const std::string link = dir.path("imu");
  const std::string log = dir.path("log");
  // Start it, wait until it says it is up (its signal handlers are installed by then; 5 s at
  // most), stop it the way systemd would, and hand back its exit status and what it printed.
  const std::string script = shell_words({ARMAP_MTI3_EMULATOR_EXE, "--link=" + link, "--rate=200", "--garbage=64"}) +
                             " >" + shell_words({log}) + " 2>&1 & pid=$!; for i in $(seq 50); do grep -q 'MTi-3 emulator' " +
                             shell_words({log}) + " && break; sleep 0.1; done; kill -TERM $pid; wait $pid; rc=$?; cat " +
                             shell_words({log}) + "; exit $rc";
  const CommandResult r = run_command("sh -c " + shell_words({script}));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("MTi-3 emulator: " + link + " -> /dev/pts/"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace armap::test
