// PcapSource: the same datagrams as the live source from a pcap written of them, a simulated
// bundle's lidar.pcap with the rig's bindings, the real RS-16 capture, and hostile files.
#include "armap/net/pcap_source.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/net/udp_source.hpp"
#include "armap/io/io_error.hpp"
#include "armap/io/pcap_reader.hpp"
#include "armap/io/pcap_writer.hpp"
#include "armap/test/scratch_dir.hpp"
#include "loopback_sender.hpp"
#include "received.hpp"

namespace armap::net {
namespace {

namespace fs = std::filesystem;
using test::Received;

struct TempDir : ::armap::test::ScratchDir {
  TempDir() : ScratchDir("armap-net-test") {}
};

std::string env_or_empty(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? v : "";
}

void write_pcap(const std::string& path, const std::vector<Received>& datagrams) {
  io::PcapWriter writer(path);
  std::vector<std::uint8_t> frame;
  std::uint16_t ip_id = 0;
  for (const auto& d : datagrams) {
    io::build_udp_frame_into(frame, d.src, d.dst, d.payload, ip_id++);
    writer.write(d.host_ns, frame);
  }
  writer.close();
}

UdpBinding binding(const std::string& label, std::uint16_t port, PortRole role = PortRole::kMsop) {
  UdpBinding b;
  b.label = label;
  b.local_ip = {127, 0, 0, 1};
  b.port = port;
  b.role = role;
  return b;
}

// Datagrams received live on two ports, written to a pcap as a recorder would (capture time =
// kernel receive time), read back through PcapSource with the same bindings: identical in every
// field, in the same order per binding.
TEST(PcapSource, YieldsTheSameDatagramsAsTheLiveSource) {
  UdpSourceOptions options;
  options.warn = [](std::string_view) {};
  UdpSource live({binding("msop", 0), binding("difop", 0, PortRole::kDifop)}, options);
  test::LoopbackSender sender;
  std::vector<std::vector<std::uint8_t>> msop, difop;
  for (std::uint32_t i = 0; i < 300; ++i) msop.push_back(test::numbered_payload(i, 1248));
  for (std::uint32_t i = 0; i < 3; ++i) difop.push_back(test::numbered_payload(5000 + i, 1248));
  sender.send_burst(live.local_endpoint(0).port, msop);
  sender.send_burst(live.local_endpoint(1).port, difop);
  const auto received = test::drain(live, msop.size() + difop.size());
  ASSERT_EQ(received.size(), msop.size() + difop.size());

  TempDir dir;
  const std::string path = (dir.root() / "lidar.pcap").string();
  write_pcap(path, received);

  std::vector<UdpBinding> bindings = live.bindings();
  for (std::size_t i = 0; i < bindings.size(); ++i) bindings[i].port = live.local_endpoint(i).port;
  PcapSource file(path, {bindings, true, false});
  EXPECT_FALSE(file.is_live());
  const auto replayed = test::drain(file, received.size() + 1);
  EXPECT_TRUE(file.end_of_stream());
  EXPECT_TRUE(file.error().empty()) << file.error();
  ASSERT_EQ(replayed.size(), received.size());
  for (std::size_t i = 0; i < received.size(); ++i) {
    EXPECT_EQ(replayed[i].host_ns, received[i].host_ns) << i;
    EXPECT_EQ(replayed[i].src, received[i].src) << i;
    EXPECT_EQ(replayed[i].dst, received[i].dst) << i;
    EXPECT_EQ(replayed[i].binding, received[i].binding) << i;
    EXPECT_EQ(replayed[i].wire_size, received[i].wire_size) << i;
    EXPECT_EQ(replayed[i].payload, received[i].payload) << i;
  }
  EXPECT_EQ(file.stats().records, received.size());
  EXPECT_EQ(file.stats().datagrams, received.size());
  EXPECT_EQ(file.stats().not_udp + file.stats().unmatched, 0U);
}

// A simulated bundle: every frame of lidar.pcap is a lidar datagram on one of the rig's four
// bindings, from that lidar's address, 1248 bytes, capture times never decreasing.
TEST(PcapSource, ReadsASimulatedBundleWithTheRigBindings) {
  const std::string build = env_or_empty("ARMAP_BINARY_DIR");
  const fs::path sim = fs::path(build) / "tools" / "armap-sim";
  if (build.empty() || !fs::exists(sim)) GTEST_SKIP() << "armap-sim not built at " << sim;
  TempDir dir;
  const fs::path bundle = dir.root() / "bundle";
  const std::string cmd = sim.string() + " --scene office --seed 3 --duration 1 --no-map --quiet --out " +
                          bundle.string() + " > " + (dir.root() / "sim.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

  std::ifstream manifest_in(bundle / "manifest.json");
  const auto manifest = nlohmann::json::parse(manifest_in);
  const config::RigConfig rig = config::parse_rig_config(manifest.at("rig_yaml").get<std::string>(), "manifest");
  const auto bindings = lidar_bindings(rig, BindAddress::kRigHostIp);
  ASSERT_EQ(bindings.size(), 4U);

  std::uint64_t frames = 0;
  {
    io::PcapReader reader((bundle / "lidar.pcap").string());
    io::PcapRecord r;
    while (reader.next(r)) ++frames;
  }
  PcapSource source((bundle / "lidar.pcap").string(), {bindings, true, true});
  const auto got = test::drain(source, frames + 1);
  EXPECT_TRUE(source.error().empty()) << source.error();
  ASSERT_EQ(got.size(), frames);
  std::vector<std::size_t> per_binding(4, 0);
  HostNs previous_ns = 0;
  for (const auto& d : got) {
    ASSERT_LT(d.binding, 4);
    ++per_binding[d.binding];
    EXPECT_EQ(d.payload.size(), 1248U);
    EXPECT_EQ(d.src.ip, *bindings[d.binding].expected_src_ip);
    EXPECT_EQ(d.src.port, d.dst.port);  // rig.md: source port equals destination port
    EXPECT_GE(d.host_ns, previous_ns);
    previous_ns = d.host_ns;
  }
  // One second of an RS-16 at 600 rpm: 750 MSOP packets/s (sensors.md §1), DIFOP at 1 Hz.
  for (const std::size_t msop : {per_binding[0], per_binding[2]}) {
    EXPECT_GT(msop, 700U);
    EXPECT_LT(msop, 800U);
  }
  EXPECT_GE(per_binding[1], 1U);
  EXPECT_GE(per_binding[3], 1U);
}

// The real RS-16 capture (washing-house, read in place, never copied): 3000 MSOP datagrams on
// port 2244 and 40 DIFOP on 7788 from 192.168.1.200, as its SOURCE.md verified.
TEST(PcapSource, ReadsTheRealRs16Capture) {
  const fs::path path = fs::path(env_or_empty("ARMAP_SHARED_DATA")) / "rs16-washing-house" / "rs16_washing_house.pcap";
  if (!fs::exists(path)) GTEST_SKIP() << path << " not present";
  std::vector<UdpBinding> bindings{binding("msop", 2244), binding("difop", 7788, PortRole::kDifop)};
  bindings[0].expected_src_ip = bindings[1].expected_src_ip = io::Ipv4Address{192, 168, 1, 200};
  PcapSource source(path.string(), {bindings, false, true});
  const auto got = test::drain(source, 10000);
  EXPECT_TRUE(source.error().empty()) << source.error();
  EXPECT_EQ(source.truncated_tail_bytes(), 0U);
  std::size_t msop = 0, difop = 0;
  HostNs first_ns = 0, last_ns = 0;
  for (const auto& d : got) {
    EXPECT_EQ(d.payload.size(), 1248U);
    EXPECT_EQ(d.src.ip, (io::Ipv4Address{192, 168, 1, 200}));
    EXPECT_EQ(d.dst.ip, (io::Ipv4Address{192, 168, 1, 102}));
    if (d.binding == 0) {
      ++msop;
      // MSOP magic 55 AA 05 0A 5A A5 50 A0 (SOURCE.md).
      EXPECT_EQ(d.payload[0], 0x55);
      EXPECT_EQ(d.payload[1], 0xAA);
    } else {
      ++difop;
      EXPECT_EQ(d.payload[0], 0xA5);  // DIFOP magic A5 FF 00 5A ...
    }
    if (first_ns == 0) first_ns = d.host_ns;
    last_ns = d.host_ns;
  }
  EXPECT_EQ(msop, 3000U);
  EXPECT_EQ(difop, 40U);
  // "3040 frames, 4.0 s" (SOURCE.md).
  EXPECT_NEAR(host_to_seconds(last_ns - first_ns), 4.0, 0.1);

  // Without bindings every UDP datagram comes through, marked unbound.
  PcapSource all(path.string());
  const auto every = test::drain(all, 10000);
  EXPECT_EQ(every.size(), 3040U);
  EXPECT_EQ(every.front().binding, kNoBinding);
}

// Filters: a datagram to a port no binding has is counted, not delivered; a frame that is not
// UDP is counted with parse_udp_frame's reason.
TEST(PcapSource, CountsWhatItSkips) {
  TempDir dir;
  const std::string path = (dir.root() / "mixed.pcap").string();
  {
    io::PcapWriter writer(path);
    const io::UdpEndpoint lidar{{192, 168, 1, 200}, 6699}, host{{192, 168, 1, 102}, 6699};
    const io::UdpEndpoint other{{192, 168, 1, 50}, 5353};
    writer.write(1'000, io::build_udp_frame(lidar, host, test::numbered_payload(1, 1248), 1));
    writer.write(2'000, io::build_udp_frame(other, {{192, 168, 1, 102}, 5353}, test::numbered_payload(2, 40), 2));
    std::vector<std::uint8_t> arp(42, 0);
    arp[12] = 0x08;
    arp[13] = 0x06;  // ethertype ARP
    writer.write(3'000, arp);
    writer.write(4'000, io::build_udp_frame(lidar, host, test::numbered_payload(3, 1248), 3));
    writer.close();
  }
  PcapSource source(path, {{binding("msop", 6699)}, false, false});
  const auto got = test::drain(source, 10);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(test::sequence_of(got[0].payload), 1U);
  EXPECT_EQ(test::sequence_of(got[1].payload), 3U);
  EXPECT_EQ(got[1].host_ns, 4'000);
  EXPECT_EQ(source.stats().records, 4U);
  EXPECT_EQ(source.stats().unmatched, 1U);
  EXPECT_EQ(source.stats().not_udp, 1U);
  ASSERT_NE(source.stats().last_not_udp_reason, nullptr);

  // match_source_ip: the lidar's datagrams pass only if they come from its address.
  UdpBinding wrong_sender = binding("msop", 6699);
  wrong_sender.expected_src_ip = io::Ipv4Address{192, 168, 1, 201};
  PcapSource strict(path, {{wrong_sender}, false, true});
  EXPECT_TRUE(test::drain(strict, 10).empty());
  EXPECT_EQ(strict.stats().unmatched, 3U);
}

// A record corrupt in the middle ends the stream with the reader's reason after delivering every
// datagram before it; a cut tail ends it cleanly with the tail counted.
TEST(PcapSource, CorruptionEndsTheStreamWithAReasonAndKeepsWhatCameBefore) {
  TempDir dir;
  const std::string path = (dir.root() / "bad.pcap").string();
  const io::UdpEndpoint lidar{{192, 168, 1, 200}, 6699}, host{{192, 168, 1, 102}, 6699};
  std::uint64_t second_record_at = 0;
  {
    io::PcapWriter writer(path);
    writer.write(1'000, io::build_udp_frame(lidar, host, test::numbered_payload(1, 1248), 1));
    second_record_at = writer.bytes();
    writer.write(2'000, io::build_udp_frame(lidar, host, test::numbered_payload(2, 1248), 2));
    writer.write(3'000, io::build_udp_frame(lidar, host, test::numbered_payload(3, 1248), 3));
    writer.close();
  }
  {
    // caplen of record 2 = 0x7FFFFFFF: impossible.
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(second_record_at + 8));
    const char huge[4] = {'\xFF', '\xFF', '\xFF', '\x7F'};
    f.write(huge, 4);
  }
  PcapSource source(path);
  const auto got = test::drain(source, 10);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_TRUE(source.end_of_stream());
  EXPECT_FALSE(source.wait_readable(0));
  EXPECT_NE(source.error().find("record 2"), std::string::npos) << source.error();

  // Cut 100 bytes into the last record: two datagrams, then a clean end.
  const auto size = fs::file_size(path);
  TempDir dir2;
  const std::string cut = (dir2.root() / "cut.pcap").string();
  {
    io::PcapWriter writer(cut);
    writer.write(1'000, io::build_udp_frame(lidar, host, test::numbered_payload(1, 1248), 1));
    writer.write(2'000, io::build_udp_frame(lidar, host, test::numbered_payload(2, 1248), 2));
    writer.close();
  }
  fs::resize_file(cut, fs::file_size(cut) - 100);
  PcapSource cut_source(cut);
  EXPECT_EQ(test::drain(cut_source, 10).size(), 1U);
  EXPECT_TRUE(cut_source.error().empty());
  EXPECT_EQ(cut_source.truncated_tail_bytes(), 16U + 42U + 1248U - 100U);
  EXPECT_GT(size, 0U);

  EXPECT_THROW(PcapSource((dir.root() / "missing.pcap").string()), io::IoError);
}

// A datagram larger than the batch slot: flagged truncated, prefix kept, counted.
TEST(PcapSource, OversizedDatagramIsReportedTruncated) {
  TempDir dir;
  const std::string path = (dir.root() / "big.pcap").string();
  const auto big = test::numbered_payload(1, 4000);
  {
    io::PcapWriter writer(path);
    writer.write(1'000, io::build_udp_frame({{10, 0, 0, 1}, 1}, {{10, 0, 0, 2}, 2}, big, 1));
    writer.close();
  }
  PcapSource source(path);
  DatagramBatch batch(4, 1248);
  ASSERT_EQ(source.next(batch), 1U);
  EXPECT_TRUE(batch[0].truncated());
  EXPECT_EQ(batch[0].wire_size, 4000U);
  EXPECT_TRUE(std::equal(batch[0].payload().begin(), batch[0].payload().end(), big.begin()));
  EXPECT_EQ(source.stats().truncated, 1U);
  EXPECT_EQ(source.next(batch), 0U);
  EXPECT_TRUE(source.end_of_stream());
}

}  // namespace
}  // namespace armap::net
