// Both sources receive without allocating once constructed: 1000 datagrams through UdpSource
// (recvmmsg into the batch's own slots) and through PcapSource (record buffer reserved up front).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "armap/net/pcap_source.hpp"
#include "armap/net/udp_source.hpp"
#include "armap/io/pcap_writer.hpp"
#include "armap/test/counting_allocator.hpp"
#include "loopback_sender.hpp"

namespace armap::net {
namespace {

using ::armap::test::allocation_count;

TEST(NoAllocationPerDatagram, UdpSource) {
  UdpBinding b;
  b.label = "alloc";
  b.local_ip = {127, 0, 0, 1};
  UdpSourceOptions options;
  options.warn = [](std::string_view) {};
  UdpSource source({b}, options);
  test::LoopbackSender sender;
  std::vector<std::vector<std::uint8_t>> payloads;
  for (std::uint32_t i = 0; i < 1000; ++i) payloads.push_back(test::numbered_payload(i, 1248));
  sender.send_burst(source.local_endpoint(0).port, payloads);
  DatagramBatch batch(64, 1500);

  const std::uint64_t before = allocation_count();
  std::size_t received = 0;
  while (received < payloads.size() && source.wait_readable(1000)) received += source.next(batch);
  const std::uint64_t allocations = allocation_count() - before;

  ASSERT_EQ(received + source.stats(0).kernel_drops, payloads.size());
  EXPECT_EQ(allocations, 0U) << "allocations while receiving " << received << " datagrams";
}

TEST(NoAllocationPerDatagram, PcapSource) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("armap-net-alloc-" + std::to_string(::getpid()) + ".pcap")).string();
  {
    io::PcapWriter writer(path);
    for (std::uint32_t i = 0; i < 1000; ++i) {
      writer.write(1'000'000 + i, io::build_udp_frame({{192, 168, 1, 200}, 6699}, {{192, 168, 1, 102}, 6699},
                                                      test::numbered_payload(i, 1248), static_cast<std::uint16_t>(i)));
    }
    writer.close();
  }
  UdpBinding b;
  b.label = "lidar_h/msop";
  b.port = 6699;
  const std::uint64_t before_construction = allocation_count();
  PcapSource source(path, {{b}, false, false});
  DatagramBatch batch(64, 1500);
  // Construction allocates (reader buffer, record buffer): proof the counter is in effect.
  ASSERT_GT(allocation_count(), before_construction);

  const std::uint64_t before = allocation_count();
  std::size_t received = 0;
  while (source.next(batch) > 0) received += batch.size();
  const std::uint64_t allocations = allocation_count() - before;

  std::filesystem::remove(path);
  EXPECT_EQ(received, 1000U);
  EXPECT_TRUE(source.error().empty());
  EXPECT_EQ(allocations, 0U) << "allocations while reading " << received << " datagrams";
}

}  // namespace
}  // namespace armap::net
