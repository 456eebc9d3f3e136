#include "armap/bundle/manifest.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace armap::bundle {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("armap_manifest_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

Manifest sample() {
  Manifest m;
  m.format_version = 1;
  m.software_version = "armap-sim 0.1.0";
  m.rig_yaml = "format_version: 1\n";
  m.rig_source = "/x/rig.yaml";
  m.start_host_ns = 1'700'000'000'123'456'789;
  m.end_host_ns = 1'700'000'060'000'000'001;
  m.files["lidar.pcap"] = {123456789012ULL, 90000};
  m.closing_state = ClosingState::kClean;
  m.extra["simulation"] = {{"seed", 7}};
  return m;
}

TEST(Manifest, RoundTripKeepsEveryFieldAndUnknownOnes) {
  const fs::path dir = temp_dir("rt");
  write_manifest((dir / "manifest.json").string(), sample());
  EXPECT_FALSE(fs::exists(dir / "manifest.json.tmp"));
  const Manifest m = read_manifest((dir / "manifest.json").string());
  EXPECT_EQ(m.software_version, "armap-sim 0.1.0");
  EXPECT_EQ(m.start_host_ns, 1'700'000'000'123'456'789);
  EXPECT_EQ(m.end_host_ns, 1'700'000'060'000'000'001);
  EXPECT_EQ(m.files.at("lidar.pcap").bytes, 123456789012ULL);
  EXPECT_EQ(m.files.at("lidar.pcap").records, 90000u);
  EXPECT_EQ(m.closing_state, ClosingState::kClean);
  EXPECT_EQ(m.extra["simulation"]["seed"], 7);
  fs::remove_all(dir);
}

TEST(Manifest, ErrorsNameTheKey) {
  nlohmann::json j = to_json(sample());
  j.erase("closing_state");
  try {
    manifest_from_json(j);
    FAIL() << "accepted a manifest without closing_state";
  } catch (const ManifestError& e) {
    EXPECT_NE(std::string(e.what()).find("closing_state"), std::string::npos) << e.what();
  }
  j = to_json(sample());
  j["closing_state"] = "half";
  EXPECT_THROW(manifest_from_json(j), ManifestError);
  j = to_json(sample());
  j["files"]["lidar.pcap"]["bytes"] = "many";
  EXPECT_THROW(manifest_from_json(j), ManifestError);
  EXPECT_THROW(manifest_from_json(nlohmann::json::array()), ManifestError);
}

TEST(Manifest, BrokenJsonNamesTheFile) {
  const fs::path dir = temp_dir("broken");
  std::ofstream(dir / "manifest.json") << "{\"format_version\": 1, ";
  try {
    read_manifest((dir / "manifest.json").string());
    FAIL();
  } catch (const ManifestError& e) {
    EXPECT_NE(std::string(e.what()).find("manifest.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("JSON"), std::string::npos);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace armap::bundle
