// BundleReader on small hand-made bundles: host-time merge, IMU-to-pulse pairing across a lost
// pulse and a corrupt message, and exact reporting of a truncated tail.
#include "armap/bundle/bundle_reader.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "bundle_test_util.hpp"

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/bundle_writer.hpp"
#include "armap/io/udp_frame.hpp"
#include "armap/io/xbus_stream.hpp"

namespace armap::bundle {
namespace {

namespace fs = std::filesystem;
using test::rig_text;

constexpr HostNs kT0 = 1'778'578'200'000'000'000;  // host realtime of the first PPS
constexpr std::uint64_t kFirstSeq = 0xFFFFFFF0u;   // wraps during the test

fs::path fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("armap_reader_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

io::CanLogRecord can_frame(HostNs host, std::uint16_t id, std::uint64_t a, std::uint32_t b, bool u64) {
  io::CanLogRecord r;
  r.host_ns = host;
  r.interface = "can0";
  r.can_id = id;
  r.dlc = 8;
  for (int k = 0; k < 8; ++k) {
    const std::uint64_t v = u64 ? a : (k < 4 ? a : b);
    const int shift = u64 ? 8 * k : 8 * (k % 4);
    r.data[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(v >> shift);
  }
  return r;
}

std::vector<std::uint8_t> mtdata2(std::uint16_t counter, std::uint32_t stf) {
  const std::vector<std::uint8_t> payload = {0x10,
                                             0x20,
                                             2,
                                             static_cast<std::uint8_t>(counter >> 8),
                                             static_cast<std::uint8_t>(counter),
                                             0x10,
                                             0x60,
                                             4,
                                             static_cast<std::uint8_t>(stf >> 24),
                                             static_cast<std::uint8_t>(stf >> 16),
                                             static_cast<std::uint8_t>(stf >> 8),
                                             static_cast<std::uint8_t>(stf)};
  return io::xbus_encode(0x36, payload);
}

// 30 pulses from kFirstSeq (the 4th one's frame lost), a PPS, 30 IMU messages answering them
// (PacketCounter from 65530, wrapping; optionally the `corrupt`-th one with a bad checksum), and a
// few lidar datagrams in between.
void write_bundle(const fs::path& dir, int corrupt) {
  BundleWriterOptions o;
  o.software_version = "test";
  o.rig_yaml = rig_text();
  o.rig_source = "rig.yaml";
  BundleWriter w(dir.string(), o);
  w.write_can(can_frame(kT0, 0x080, 1'778'578'200'000'000ULL, 0, true));
  for (int n = 0; n < 30; ++n) {
    const HostNs host = kT0 + 300'000 + n * 10'000'000LL;
    if (n != 3)
      w.write_can(can_frame(host, 0x081, static_cast<std::uint32_t>(kFirstSeq + n),
                            static_cast<std::uint32_t>(n * 10000), false));
    auto bytes = mtdata2(static_cast<std::uint16_t>(65530 + n), 1000u + 100u * static_cast<std::uint32_t>(n));
    if (n == corrupt) bytes[6] ^= 0x40;
    w.write_imu_bytes(bytes, n == corrupt ? 0 : 1);
    if (n % 5 == 2) {
      const std::vector<std::uint8_t> payload(1248, 0xAB);
      const auto frame = io::build_udp_frame({{192, 168, 1, 200}, 6699}, {{192, 168, 1, 102}, 6699}, payload,
                                             static_cast<std::uint16_t>(n));
      w.write_lidar_frame(host + 1'000'000, frame);
    }
  }
  const std::vector<std::uint8_t> garbage = {0x00, 0x13, 0x37, 0x42};
  w.write_imu_bytes(garbage, 0);
  w.close();
}

TEST(BundleReader, MergesInHostTimeAndPairsImuWithPulses) {
  const fs::path dir = fresh_dir("merge");
  write_bundle(dir, -1);
  BundleReader reader(dir.string());
  EXPECT_EQ(reader.rig().lidars.size(), 2u);
  BundleRecord r;
  HostNs last = 0;
  int imu = 0, can = 0, lidar = 0;
  while (reader.next(r)) {
    EXPECT_GE(r.host_ns, last);
    last = r.host_ns;
    if (r.kind == StreamKind::kImu) {
      ASSERT_TRUE(r.imu.paired) << "message " << imu;
      EXPECT_EQ(r.imu.pulse_seq, kFirstSeq + static_cast<std::uint64_t>(imu));
      EXPECT_EQ(r.imu.pulse_logged, imu != 3);
      // The lost pulse is bridged by interpolation: its time is its neighbours' midpoint.
      EXPECT_EQ(r.host_ns, kT0 + 300'000 + imu * 10'000'000LL);
      ++imu;
    } else if (r.kind == StreamKind::kCan) {
      ++can;
    } else {
      EXPECT_EQ(r.lidar.lidar_index, 0);
      EXPECT_FALSE(r.lidar.is_difop);
      EXPECT_EQ(r.lidar.udp.payload.size(), 1248u);
      ++lidar;
    }
  }
  EXPECT_EQ(imu, 30);
  EXPECT_EQ(can, 1 + 29);
  EXPECT_EQ(lidar, 6);
  EXPECT_EQ(reader.imu_garbage_bytes(), 4u);
  for (const auto& t : reader.tails()) EXPECT_EQ(t.truncated_tail_bytes, 0u) << t.file;
  fs::remove_all(dir);
}

TEST(BundleReader, CorruptFirstMessageStillCountsAsAnAnsweredPulse) {
  const fs::path dir = fresh_dir("corrupt");
  write_bundle(dir, 0);
  BundleReader reader(dir.string());
  BundleRecord r;
  int imu = 0;
  while (reader.next(r)) {
    if (r.kind != StreamKind::kImu) continue;
    ASSERT_TRUE(r.imu.paired);
    EXPECT_EQ(r.imu.pulse_seq, kFirstSeq + 1 + static_cast<std::uint64_t>(imu));
    ++imu;
  }
  EXPECT_EQ(imu, 29);
  // The corrupt frame itself, plus any false preamble inside it (PacketCounter 0xFFFA holds an FA).
  EXPECT_GE(reader.imu_bad_checksums(), 1u);
  fs::remove_all(dir);
}

TEST(BundleReader, TruncatedStreamsReadToTheirLastCompleteRecord) {
  const fs::path dir = fresh_dir("trunc");
  write_bundle(dir, -1);
  const auto pcap = dir / kLidarPcap;
  const auto can = dir / kCanLog;
  fs::resize_file(pcap, fs::file_size(pcap) - 100);  // the last datagram loses 100 bytes
  fs::resize_file(can, fs::file_size(can) - 7);      // the last line loses its end
  BundleReader reader(dir.string());
  BundleRecord r;
  int lidar = 0, can_frames = 0;
  while (reader.next(r)) {
    if (r.kind == StreamKind::kLidar) ++lidar;
    if (r.kind == StreamKind::kCan) ++can_frames;
  }
  EXPECT_EQ(lidar, 5);
  EXPECT_EQ(can_frames, 29);
  for (const auto& t : reader.tails()) {
    if (t.file == kLidarPcap) {
      EXPECT_EQ(t.truncated_tail_bytes, 16u + 42u + 1248u - 100u);
    }
    if (t.file == kCanLog) {
      EXPECT_GT(t.truncated_tail_bytes, 0u);
    }
  }
  fs::remove_all(dir);
}

TEST(BundleReader, RefusesToOverwriteABundle) {
  const fs::path dir = fresh_dir("twice");
  write_bundle(dir, -1);
  BundleWriterOptions o;
  o.rig_yaml = rig_text();
  EXPECT_THROW(BundleWriter(dir.string(), o), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace armap::bundle
