// A recording cut off by a power loss: the manifest still says "recording", the pcap ends inside
// a record. Recovery rewrites only the manifest, with what is really there.
#include "armap/bundle/bundle_recovery.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "bundle_test_util.hpp"

#include "armap/bundle/bundle_check.hpp"
#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/bundle_writer.hpp"
#include "armap/io/udp_frame.hpp"

namespace armap::bundle {
namespace {

namespace fs = std::filesystem;
using test::file_text;
using test::rig_text;

TEST(BundleRecovery, RewritesOnlyTheManifestWithWhatIsReallyThere) {
  const fs::path dir = fs::temp_directory_path() / ("armap_recovery_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  {
    BundleWriterOptions o;
    o.software_version = "test";
    o.rig_yaml = rig_text();
    BundleWriter w(dir.string(), o);
    const std::vector<std::uint8_t> payload(1248, 0x11);
    for (int i = 0; i < 10; ++i) {
      const auto frame = io::build_udp_frame({{192, 168, 1, 200}, 6699}, {{192, 168, 1, 102}, 6699}, payload,
                                             static_cast<std::uint16_t>(i));
      w.write_lidar_frame(1'700'000'000'000'000'000 + i * 1'000'000LL, frame);
      if (i == 4) w.sync();  // the last manifest the recorder managed to write
    }
    // No close(): the power goes.
  }
  fs::resize_file(dir / kLidarPcap, fs::file_size(dir / kLidarPcap) - 500);
  const std::string pcap_before = file_text(dir / kLidarPcap);

  EXPECT_EQ(read_manifest((dir / kManifest).string()).closing_state, ClosingState::kRecording);
  const CheckReport before = check_bundle(dir.string());
  EXPECT_FALSE(before.ok());

  const RecoveryResult r = recover_bundle(dir.string());
  EXPECT_EQ(r.manifest.closing_state, ClosingState::kRecovered);
  EXPECT_EQ(r.manifest.files.at(kLidarPcap).records, 9u);
  EXPECT_EQ(r.manifest.files.at(kLidarPcap).bytes, fs::file_size(dir / kLidarPcap));
  EXPECT_EQ(r.manifest.end_host_ns, 1'700'000'000'000'000'000 + 8 * 1'000'000LL);
  for (const auto& t : r.tails) {
    if (t.file == kLidarPcap) {
      EXPECT_EQ(t.truncated_tail_bytes, 16u + 1290u - 500u);
    }
  }
  EXPECT_EQ(file_text(dir / kLidarPcap), pcap_before) << "recovery must not touch the streams";

  const Manifest reread = read_manifest((dir / kManifest).string());
  EXPECT_EQ(reread.closing_state, ClosingState::kRecovered);
  // The bundle is now a closed one whose tail is reported, not an error.
  const CheckReport after = check_bundle(dir.string());
  bool tail_warned = false;
  for (const auto& w : after.warnings())
    tail_warned |= w.find("lidar.pcap: 806 bytes after the last complete record dropped (an incomplete record)") !=
                   std::string::npos;
  EXPECT_TRUE(tail_warned);
  for (const auto& e : after.errors()) {
    EXPECT_EQ(e.find("closing_state"), std::string::npos) << e;
    EXPECT_EQ(e.find("dropped"), std::string::npos) << e;
  }
  EXPECT_THROW(recover_bundle(dir.string() + "/nope"), std::exception);
  fs::remove_all(dir);
}

TEST(BundleRecovery, RefusesACleanBundle) {
  const fs::path dir = fs::temp_directory_path() / ("armap_recovery_clean_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  {
    BundleWriterOptions o;
    o.rig_yaml = rig_text();
    BundleWriter w(dir.string(), o);
    w.close();
  }
  EXPECT_THROW(recover_bundle(dir.string()), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace armap::bundle
