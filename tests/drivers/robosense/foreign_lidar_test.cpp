// Real data of other lidars is rejected with a clear reason and yields no points:
// Velodyne VLP-16 pcaps (1206-byte data packets, 512-byte position packets) and the RoboSense
// Helios-16P ROS 2 bag (MSOP magic 55 AA 05 5A, DIFOP return mode 0x04). Read from
// $ARMAP_SHARED_DATA only; skipped when absent.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstring>
#include <map>

#include "armap/robosense/rs16_stream.hpp"
#include "pcap_payloads.hpp"

namespace armap::robosense {
namespace {

config::LidarConfig any_port_lidar() {
  config::LidarConfig l;
  l.id = "probe";
  l.model = "RS-16";
  for (std::size_t i = 0; i < 16; ++i) l.nominal_vertical_angles_rad[i] = 0.01 * static_cast<double>(i);
  return l;
}

TEST(ForeignLidar, VelodynePcapsAreRejectedByLength) {
  const char* files[] = {"vlp16-veloview/vlp-16-test-90deg-1-50-frames.pcap",
                         "velodyne-rust-lidar-utils/velodyne_example.pcap",
                         "velodyne-rust-lidar-utils/velodyne_vlp16.pcap"};
  int found = 0;
  for (const char* rel : files) {
    const std::string path = test::shared_data(rel);
    if (path.empty()) continue;
    ++found;
    // Feed every datagram as MSOP (whatever its port) and as DIFOP: nothing may pass.
    Rs16StreamOptions opt;
    opt.allow_nominal_angles = true;  // so that only the payload checks stand between bytes and points
    Rs16Stream stream(any_port_lidar(), 0, opt);
    std::map<std::size_t, std::size_t> by_size;
    for (const auto& d : test::read_udp_payloads(path)) {
      ++by_size[d.payload.size()];
      const MsopCheck m = stream.on_msop(d.payload);
      ASSERT_FALSE(m.ok());
      if (d.payload.size() == 1206) {
        ASSERT_EQ(m.status, MsopStatus::kVelodynePacket);
        ASSERT_EQ(describe(m), "1206-byte payload: a Velodyne VLP-16 packet, not RS-16 MSOP (1248 bytes)");
      } else {
        ASSERT_EQ(m.status, MsopStatus::kWrongLength);
        ASSERT_EQ(describe(m),
                  std::to_string(d.payload.size()) + "-byte payload: not an RS-16 MSOP packet (1248 bytes)");
      }
      ASSERT_EQ(stream.on_difop(d.payload).status, DifopStatus::kWrongLength);
    }
    stream.finish();
    EXPECT_GE(by_size[1206], 84u) << rel;  // SOURCE.md: 84 (rust-lidar-utils) / 1902 (VeloView) data packets
    EXPECT_EQ(stream.counters().msop_accepted, 0u);
    EXPECT_EQ(stream.scans_ready(), 0u);
    std::string sizes;
    for (const auto& [size, count] : by_size)
      sizes += " " + std::to_string(count) + " x " + std::to_string(size) + " B";
    std::printf("%s: rejected%s\n", rel, sizes.c_str());
  }
  if (found == 0) GTEST_SKIP() << "no Velodyne capture under ARMAP_SHARED_DATA";
}

// RobosenseScan (nebula robosense_msgs, CDR little endian, SOURCE.md): Header {stamp 8 B, string
// frame_id}, then uint32 count and count x RobosensePacket {stamp 8 B, uint8 is_difop,
// uint8[1500] data, uint32 size} (size 4-aligned: 1516 bytes each).
struct BagPacket {
  bool is_difop = false;
  std::vector<std::uint8_t> data;
};

std::vector<BagPacket> parse_robosense_scan(const std::uint8_t* blob, std::size_t n) {
  std::vector<BagPacket> out;
  const std::uint8_t* cdr = blob + 4;  // encapsulation header 00 01 00 00
  const std::size_t len = n - 4;
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, cdr + at, 4);
    return v;
  };
  auto align4 = [](std::size_t at) { return (at + 3) & ~std::size_t{3}; };
  std::size_t pos = 8;                       // header.stamp
  const std::uint32_t frame_len = u32(pos);  // includes the NUL
  pos = align4(pos + 4 + frame_len);
  const std::uint32_t count = u32(pos);
  pos += 4;
  for (std::uint32_t i = 0; i < count && pos + 1516 <= len; ++i) {
    BagPacket p;
    p.is_difop = cdr[pos + 8] != 0;
    const std::size_t size_at = align4(pos + 9 + 1500);
    const std::uint32_t size = u32(size_at);
    if (size > 1500) break;
    p.data.assign(cdr + pos + 9, cdr + pos + 9 + size);
    out.push_back(std::move(p));
    pos = size_at + 4;
  }
  return out;
}

TEST(ForeignLidar, HeliosBagIsNotAnRs16) {
  const std::string path = test::shared_data("helios16p-nebula/rosbag2_2023_08_03-11_02_46_0.db3");
  if (path.empty()) GTEST_SKIP() << "helios16p-nebula bag not found under ARMAP_SHARED_DATA";
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT data FROM messages ORDER BY timestamp", -1, &st, nullptr), SQLITE_OK);
  Rs16StreamOptions opt;
  opt.allow_nominal_angles = true;
  Rs16Stream stream(any_port_lidar(), 0, opt);
  std::size_t msop = 0, difop = 0;
  while (sqlite3_step(st) == SQLITE_ROW) {
    const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(st, 0));
    const auto n = static_cast<std::size_t>(sqlite3_column_bytes(st, 0));
    for (const BagPacket& p : parse_robosense_scan(blob, n)) {
      ASSERT_EQ(p.data.size(), 1248u);  // same size as RS-16: the length check alone would not do
      if (p.is_difop) {
        ++difop;
        const DifopCheck c = stream.on_difop(p.data);
        EXPECT_EQ(c.status, DifopStatus::kUnknownReturnMode);  // SOURCE.md: byte 300 = 0x04
        EXPECT_EQ(c.detail, 4);
        std::printf("Helios DIFOP: %s\n", describe(c).c_str());
      } else {
        ++msop;
        const MsopCheck c = stream.on_msop(p.data);
        ASSERT_EQ(c.status, MsopStatus::kHeliosMagic);
        if (msop == 1) std::printf("Helios MSOP: %s\n", describe(c).c_str());
      }
    }
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  EXPECT_EQ(msop, 750u);  // SOURCE.md: 5 scans x 150 MSOP
  EXPECT_EQ(difop, 1u);
  EXPECT_EQ(stream.counters().msop_accepted, 0u);
  EXPECT_EQ(stream.counters().msop_rejected[static_cast<std::size_t>(MsopStatus::kHeliosMagic)], 750u);
  stream.finish();
  EXPECT_EQ(stream.scans_ready(), 0u);
}

}  // namespace
}  // namespace armap::robosense
