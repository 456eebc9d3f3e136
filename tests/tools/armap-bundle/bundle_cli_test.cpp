// armap-bundle's subcommands on the command-line policy: `check --json` is one document that
// scripts parse, a check that finds violations exits 1 (with the same document), usage errors 2.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armap/test/scratch_dir.hpp"
#include "../tool_test.hpp"

namespace armap::test {
namespace {

namespace fs = std::filesystem;

class BundleCli : public BundleSuite<2, 4> {
 protected:
  static SplitResult bundle_tool(const std::vector<std::string>& args) { return tool(ARMAP_BUNDLE_EXE, args); }
};

TEST_F(BundleCli, CheckJsonIsOneDocumentOnStdout) {
  const SplitResult r = bundle_tool({"check", bundle_, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["tool"], "armap-bundle");
  EXPECT_EQ(j["command"], "check");
  EXPECT_EQ(j["bundle"], bundle_);
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_EQ(j["error_count"].get<std::uint64_t>(), 0u);
  EXPECT_TRUE(j["errors"].empty());
  EXPECT_EQ(j["figures"]["closing state"], "clean");
  EXPECT_GT(std::stoull(j["figures"]["pcap records"].get<std::string>()), 3000u);
  // The text report says the same.
  const SplitResult text = bundle_tool({"check", bundle_});
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("OK: 0 errors"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("pcap records             " + j["figures"]["pcap records"].get<std::string>()),
            std::string::npos)
      << text.out;
}

TEST_F(BundleCli, ViolationsExitOneWithTheDocumentStillOnStdout) {
  const fs::path bad = dir_->path("bad");
  fs::copy(bundle_, bad, fs::copy_options::recursive);
  std::ofstream(bad / "imu.xbus", std::ios::app | std::ios::binary) << "\xFA\xFF\x36";
  const SplitResult r = bundle_tool({"check", bad.string(), "--json"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_GE(j["error_count"].get<std::uint64_t>(), 1u);
  ASSERT_FALSE(j["errors"].empty());
  EXPECT_NE(j["errors"][0].get<std::string>().find("imu.xbus"), std::string::npos) << j.dump(2);
}

TEST_F(BundleCli, RigOptionTakesBothSpellings) {
  const std::string rig = source_dir() + "/firmware_config/rig.yaml";
  EXPECT_EQ(bundle_tool({"check", bundle_, "--rig=" + rig}).exit_code, 0);
  EXPECT_EQ(bundle_tool({"check", "--rig", rig, bundle_}).exit_code, 0);
  const SplitResult missing = bundle_tool({"check", bundle_, "--rig=" + dir_->path("none.yaml")});
  // The checker reports an unreadable rig as one of its findings.
  EXPECT_EQ(missing.exit_code, 1) << missing.err;
  EXPECT_NE(missing.out.find("error: " + dir_->path("none.yaml") + ": cannot open the rig file"), std::string::npos)
      << missing.out;
}

TEST_F(BundleCli, InfoAndUsageErrors) {
  const SplitResult info = bundle_tool({"info", bundle_});
  EXPECT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("closing state  clean"), std::string::npos) << info.out;
  // --json belongs to check; info has none.
  EXPECT_EQ(bundle_tool({"info", bundle_, "--json"}).exit_code, 2);
  EXPECT_EQ(bundle_tool({"check"}).exit_code, 2);
  EXPECT_EQ(bundle_tool({"verify", bundle_}).exit_code, 2);
  const SplitResult none = bundle_tool({});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("subcommand"), std::string::npos) << none.err;
  // A folder that is no bundle: bad input.
  const SplitResult empty = bundle_tool({"info", dir_->path()});
  EXPECT_EQ(empty.exit_code, 1) << empty.err;
  EXPECT_EQ(empty.err.rfind("armap-bundle: ", 0), 0u) << empty.err;
}

}  // namespace
}  // namespace armap::test
