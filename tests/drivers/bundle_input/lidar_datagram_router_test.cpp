// The one packet path: datagrams from a net::PacketSource to the right lidar's Rs16Stream, live
// (UdpSource on real loopback sockets, as the daemon will drive it) and from a recording
// (PcapSource, matched by sender and port for a bundle, by port only for a foreign capture).
#include "armap/bundle_input/lidar_datagram_router.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

#include "../net/loopback_sender.hpp"
#include "../robosense/rs16_test_packets.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/net/udp_source.hpp"
#include "armap/io/io_error.hpp"
#include "armap/io/pcap_format.hpp"
#include "armap/io/pcap_writer.hpp"
#include "armap/io/udp_frame.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::bundle_input {
namespace {

namespace rs = robosense;

config::RigConfig rig() {
  const char* src = std::getenv("ARMAP_SOURCE_DIR");
  return config::load_rig_config(std::string(src ? src : ".") + "/firmware_config/rig.yaml");
}

io::Ipv4Address ip(const std::string& text) {
  io::Ipv4Address a{};
  EXPECT_TRUE(io::parse_ipv4(text, a)) << text;
  return a;
}

// Everything waiting on the source, routed; returns how many datagrams came.
std::size_t receive_and_route(net::UdpSource& source, LidarDatagramRouter& router, std::size_t want,
                              std::vector<RoutedDatagram>& routed) {
  net::DatagramBatch batch;
  std::size_t got = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (got < want && std::chrono::steady_clock::now() < give_up) {
    if (!source.wait_readable(100)) continue;
    source.next(batch);
    for (const net::Datagram& d : batch) routed.push_back(router.route(d));
    got += batch.size();
  }
  return got;
}

TEST(LidarDatagramRouter, LiveSocketsFeedTheirLidarsStreams) {
  const config::RigConfig r = rig();
  // The rig's four bindings, on loopback with kernel-chosen ports (the rig's may be taken here).
  std::vector<net::UdpBinding> bindings = net::lidar_bindings(r, net::BindAddress::kAny);
  for (net::UdpBinding& b : bindings) {
    b.local_ip = ip("127.0.0.1");
    b.port = 0;
  }
  net::UdpSourceOptions options;
  options.receive_buffer_bytes = 0;
  net::UdpSource source(bindings, options);
  LidarDatagramRouter router(r, source.bindings());
  ASSERT_TRUE(router.has_stream(0) && router.has_stream(1));
  const auto port_of = [&](int lidar, net::PortRole role) {
    return source.local_endpoint(static_cast<std::size_t>(2 * lidar + (role == net::PortRole::kDifop ? 1 : 0))).port;
  };

  net::test::LoopbackSender sender;
  std::vector<RoutedDatagram> routed;
  // DIFOP first (its angles are what MSOP decoding waits for), to both lidars.
  sender.send_one(port_of(1, net::PortRole::kDifop), rs::test::make_difop());
  sender.send_one(port_of(0, net::PortRole::kDifop), rs::test::make_difop());
  ASSERT_EQ(receive_and_route(source, router, 2, routed), 2u);
  std::vector<std::vector<std::uint8_t>> msop;
  for (std::uint32_t seq = 1; seq <= 3; ++seq) msop.push_back(rs::test::make_msop(100 * seq, 40, 2000, seq));
  ASSERT_EQ(sender.send_burst(port_of(1, net::PortRole::kMsop), msop), 3u);
  ASSERT_EQ(receive_and_route(source, router, 3, routed), 3u);

  ASSERT_EQ(routed.size(), 5u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(routed[i].role, net::PortRole::kDifop);
    EXPECT_TRUE(routed[i].difop.ok()) << rs::describe(routed[i].difop);
  }
  EXPECT_NE(routed[0].lidar, routed[1].lidar);
  for (std::size_t i = 2; i < 5; ++i) {
    EXPECT_EQ(routed[i].lidar, 1);
    EXPECT_EQ(routed[i].role, net::PortRole::kMsop);
    EXPECT_TRUE(routed[i].msop.ok()) << rs::describe(routed[i].msop);
  }
  EXPECT_EQ(router.stream(1).counters().msop_accepted, 3u);
  EXPECT_EQ(router.stream(1).counters().difop_accepted, 1u);
  EXPECT_EQ(router.stream(0).counters().msop_accepted, 0u);
  EXPECT_EQ(router.stream(0).counters().difop_accepted, 1u);
  EXPECT_EQ(router.unrouted(), 0u);
}

// A recording with the rig's lidar_t, a stranger on its MSOP port, another port and a non-UDP frame.
std::string write_recording(const test::ScratchDir& dir, const config::RigConfig& r) {
  const config::LidarConfig& t = r.lidars.at(1);
  const io::UdpEndpoint lidar_msop{ip(t.lidar_ip), t.msop_port}, lidar_difop{ip(t.lidar_ip), t.difop_port};
  const io::UdpEndpoint host_msop{ip(t.host_ip), t.msop_port}, host_difop{ip(t.host_ip), t.difop_port};
  const std::string path = dir.path("lidar.pcap");
  io::PcapWriter w(path);
  HostNs t_ns = 1'700'000'000'000'000'000;
  const auto put = [&](const io::UdpEndpoint& from, const io::UdpEndpoint& to, const std::vector<std::uint8_t>& p) {
    w.write(t_ns += 1'000'000, io::build_udp_frame(from, to, p, 1));
  };
  put(lidar_difop, host_difop, rs::test::make_difop());
  put(lidar_msop, host_msop, rs::test::make_msop(0, 40, 2000, 1));
  put({ip("10.0.0.9"), t.msop_port}, host_msop, rs::test::make_msop(480, 40, 2000, 2));  // a replay from elsewhere
  put(lidar_msop, {ip(t.host_ip), 9999}, rs::test::make_msop(960, 40, 2000, 3));         // no lidar's port
  w.write(t_ns += 1'000'000, std::vector<std::uint8_t>(60, 0xAB));                       // not IPv4/UDP
  w.close();
  return path;
}

TEST(LidarDatagramRouter, BundleRecordingIsMatchedBySenderAndPort) {
  test::ScratchDir dir("lidar-router");
  const config::RigConfig r = rig();
  net::PcapSource source(write_recording(dir, r), lidar_pcap_options(r, LidarMatch::kSenderAndPort));
  LidarDatagramRouter router(r, source.bindings());
  net::DatagramBatch batch;
  std::vector<RoutedDatagram> routed;
  while (source.next(batch) > 0) {
    for (const net::Datagram& d : batch) routed.push_back(router.route(d));
  }
  ASSERT_EQ(routed.size(), 2u);
  EXPECT_EQ(routed[0].lidar, 1);
  EXPECT_EQ(routed[0].role, net::PortRole::kDifop);
  EXPECT_EQ(routed[1].lidar, 1);
  EXPECT_EQ(routed[1].role, net::PortRole::kMsop);
  EXPECT_TRUE(routed[1].msop.ok()) << rs::describe(routed[1].msop);
  EXPECT_EQ(source.stats().unmatched, 2u);  // the stranger and the other port
  EXPECT_EQ(source.stats().not_udp, 1u);
  EXPECT_EQ(router.stream(1).counters().msop_accepted, 1u);
}

TEST(LidarDatagramRouter, ForeignCaptureOfOneLidarIsMatchedByPortOnly) {
  test::ScratchDir dir("lidar-router");
  const config::RigConfig r = rig();
  net::PcapSource source(write_recording(dir, r), lidar_pcap_options(r, LidarMatch::kPortOnly, 1));
  LidarDatagramRouter router(r, source.bindings());
  EXPECT_FALSE(router.has_stream(0));  // only the lidar asked for is decoded
  ASSERT_TRUE(router.has_stream(1));
  net::DatagramBatch batch;
  while (source.next(batch) > 0) {
    for (const net::Datagram& d : batch) EXPECT_EQ(router.route(d).lidar, 1);
  }
  EXPECT_EQ(router.stream(1).counters().msop_accepted, 2u);  // the stranger's too
  EXPECT_EQ(router.stream(1).counters().difop_accepted, 1u);
  EXPECT_EQ(source.stats().unmatched, 1u);
}

TEST(LidarDatagramRouter, DatagramsOfNoLidarAreCountedNotDecoded) {
  test::ScratchDir dir("lidar-router");
  const config::RigConfig r = rig();
  net::PcapSource source(write_recording(dir, r));  // no bindings: every datagram is kNoBinding
  LidarDatagramRouter router(r, source.bindings());
  EXPECT_FALSE(router.has_stream(0) || router.has_stream(1));
  net::DatagramBatch batch;
  while (source.next(batch) > 0) {
    for (const net::Datagram& d : batch) EXPECT_EQ(router.route(d).lidar, -1);
  }
  EXPECT_EQ(router.unrouted(), 4u);

  std::vector<net::UdpBinding> bad = net::lidar_bindings(r, net::BindAddress::kAny);
  bad[0].lidar_index = 2;  // the rig has two lidars
  EXPECT_THROW(LidarDatagramRouter(r, bad), std::invalid_argument);
}

TEST(LidarDatagramRouter, CorruptRecordingThrowsOnceTheDatagramsBeforeItAreDelivered) {
  test::ScratchDir dir("lidar-router");
  const config::RigConfig r = rig();
  const std::string path = write_recording(dir, r);
  {
    // A record header whose caplen no pcap can have, followed by good records again: corruption
    // mid-file, not a garbage tail (which readers drop and report, core/io's DroppedTail).
    const std::vector<std::uint8_t> bytes = test::read_file(path);
    const std::string good(bytes.begin() + static_cast<std::ptrdiff_t>(io::kPcapGlobalHeaderSize), bytes.end());
    std::ofstream out(path, std::ios::binary | std::ios::app);
    const std::uint8_t header[16] = {0, 0, 0, 0x65, 0, 0, 0, 0, 0xFF, 0xFF, 0xFF, 0x0F, 0, 0, 0, 0};
    out.write(reinterpret_cast<const char*>(header), sizeof header);
    out << std::string(64, 'x') << good;
  }
  net::PcapSource source(path, lidar_pcap_options(r, LidarMatch::kSenderAndPort));
  LidarDatagramRouter router(r, source.bindings());
  net::DatagramBatch batch;
  ASSERT_EQ(source.next(batch), 2u);
  for (const net::Datagram& d : batch) router.route(d);
  EXPECT_THROW(source.next(batch), io::IoError);
  EXPECT_NE(source.error().find("record 6"), std::string::npos) << source.error();
  EXPECT_EQ(router.stream(1).counters().msop_accepted, 1u);
}

}  // namespace
}  // namespace armap::bundle_input
