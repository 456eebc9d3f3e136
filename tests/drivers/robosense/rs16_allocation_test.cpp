// Zero heap allocations per packet in steady state (the daemon's hot path): a counting global
// operator new around Rs16Stream fed MSOP and DIFOP at the real rates (a DIFOP per 75 MSOP), with
// scans recycled through take_scan().
#include <gtest/gtest.h>

#include <numbers>

#include "armap/robosense/rs16_stream.hpp"
#include "armap/test/counting_allocator.hpp"
#include "pcap_payloads.hpp"
#include "rs16_test_packets.hpp"

namespace armap::robosense {
namespace {

config::LidarConfig lidar(std::uint16_t msop_port, std::uint16_t difop_port) {
  config::LidarConfig l;
  l.id = "lidar_h";
  l.model = "RS-16";
  l.msop_port = msop_port;
  l.difop_port = difop_port;
  return l;
}

TEST(Rs16Allocation, SyntheticStreamSteadyStateAllocatesNothing) {
  Rs16Stream s(lidar(6699, 7788), 0);
  // Prebuilt packets: 20 rotations of a 600 rpm rotor.
  std::vector<std::vector<std::uint8_t>> packets;
  std::int64_t t_us = 0;
  for (int i = 0; i < 75 * 20; ++i) {
    const int sec = static_cast<int>(t_us / 1000000);
    const int us = static_cast<int>(t_us % 1000000);
    packets.push_back(test::make_msop(static_cast<unsigned>(i * 480 % 36000), 40, 1000 + static_cast<unsigned>(i % 500),
                                      static_cast<std::uint32_t>(i + 1),
                                      {2026, 5, 12, 9, 30, sec, us / 1000, us % 1000}));
    t_us += 1332;
  }
  const auto difop = test::make_difop();
  Scan scan;
  std::uint64_t during = 0;
  std::size_t scans = 0;
  for (std::size_t i = 0; i < packets.size(); ++i) {
    if (i == 75 * 5) during = ::armap::test::allocation_count();  // after 5 rotations of warm-up
    if (i % 75 == 0) {
      ASSERT_TRUE(s.on_difop(difop).ok());
    }
    ASSERT_TRUE(s.on_msop(packets[i]).ok());
    while (s.take_scan(scan)) ++scans;
  }
  const std::uint64_t allocations = ::armap::test::allocation_count() - during;
  EXPECT_EQ(allocations, 0u) << "over " << 75 * 15 << " packets";
  EXPECT_GE(scans, 19u);
}

TEST(Rs16Allocation, RealCaptureSteadyStateAllocatesNothing) {
  const std::string path = test::shared_data("rs16-washing-house/rs16_washing_house.pcap");
  if (path.empty()) GTEST_SKIP() << "real capture not found under ARMAP_SHARED_DATA";
  const auto datagrams = test::read_udp_payloads(path);
  Rs16Stream s(lidar(2244, 7788), 0);
  Scan scan;
  std::uint64_t before = 0;
  std::size_t msop = 0;
  for (const auto& d : datagrams) {
    if (msop == 75 * 5 && before == 0) before = ::armap::test::allocation_count();
    if (d.dst_port == 2244) {
      ASSERT_TRUE(s.on_msop(d.payload).ok());
      ++msop;
    } else {
      ASSERT_TRUE(s.on_difop(d.payload).ok());
    }
    while (s.take_scan(scan)) {
    }
  }
  EXPECT_EQ(::armap::test::allocation_count() - before, 0u) << "over " << msop - 75 * 5 << " packets";
}

}  // namespace
}  // namespace armap::robosense
