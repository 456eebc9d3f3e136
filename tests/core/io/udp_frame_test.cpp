#include "armap/io/udp_frame.hpp"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "armap/io/byte_order.hpp"
#include "armap/io/pcap_format.hpp"
#include "armap/io/pcap_reader.hpp"
#include "armap/io/pcap_writer.hpp"
#include "io_test_util.hpp"

namespace armap::io {
namespace {

const UdpEndpoint kLidarH{{192, 168, 1, 200}, 6699};  // rig.md: lidar_h MSOP
const UdpEndpoint kHost{{192, 168, 1, 102}, 6699};

std::vector<std::uint8_t> payload_of(std::size_t n) {
  std::vector<std::uint8_t> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(i * 13 + 5);
  return p;
}

UdpView parse_ok(std::span<const std::uint8_t> frame, std::uint32_t linktype = kLinktypeEthernet) {
  UdpView v;
  const char* why = nullptr;
  EXPECT_TRUE(parse_udp_frame(frame, linktype, v, &why)) << (why ? why : "");
  return v;
}

std::string reject_reason(std::span<const std::uint8_t> frame, std::uint32_t linktype = kLinktypeEthernet) {
  UdpView v;
  const char* why = nullptr;
  if (parse_udp_frame(frame, linktype, v, &why)) return "accepted";
  return why == nullptr ? "no reason" : why;
}

TEST(UdpFrame, LayoutOfABuiltFrame) {
  const auto payload = payload_of(1248);
  const auto f = build_udp_frame(kLidarH, kHost, payload, 0x1234);
  ASSERT_EQ(f.size(), 14U + 20U + 8U + 1248U);
  // Locally administered unicast MACs derived from the IPs.
  EXPECT_EQ(std::vector<std::uint8_t>(f.begin(), f.begin() + 6),
            (std::vector<std::uint8_t>{0x02, 0, 192, 168, 1, 102}));
  EXPECT_EQ(std::vector<std::uint8_t>(f.begin() + 6, f.begin() + 12),
            (std::vector<std::uint8_t>{0x02, 0, 192, 168, 1, 200}));
  EXPECT_EQ(load_be16(f.data() + 12), 0x0800);
  EXPECT_EQ(f[14], 0x45);
  EXPECT_EQ(load_be16(f.data() + 16), 20 + 8 + 1248);
  EXPECT_EQ(load_be16(f.data() + 18), 0x1234);
  EXPECT_EQ(f[23], 17);
  EXPECT_EQ(load_be16(f.data() + 34), 6699);
  EXPECT_EQ(load_be16(f.data() + 38), 8 + 1248);
  EXPECT_TRUE(std::equal(payload.begin(), payload.end(), f.begin() + 42));
}

// RFC 1071's own worked example: the ones' complement sum of 00 01 f2 03 f4 f5 f6 f7 is ddf2.
TEST(UdpFrame, InternetChecksumMatchesRfc1071Example) {
  const std::vector<std::uint8_t> b{0x00, 0x01, 0xf2, 0x03, 0xf4, 0xf5, 0xf6, 0xf7};
  EXPECT_EQ(internet_checksum_sum(b), 0xddf2);
  const std::vector<std::uint8_t> odd{0x01};
  EXPECT_EQ(internet_checksum_sum(odd), 0x0100);
}

// A header with a known checksum, from Wikipedia's "IPv4 header checksum" example: b861.
TEST(UdpFrame, Ipv4HeaderChecksumKnownVector) {
  const std::vector<std::uint8_t> h{0x45, 0x00, 0x00, 0x73, 0x00, 0x00, 0x40, 0x00, 0x40, 0x11,
                                    0xb8, 0x61, 0xc0, 0xa8, 0x00, 0x01, 0xc0, 0xa8, 0x00, 0xc7};
  EXPECT_TRUE(ipv4_header_checksum_ok(h));
  auto bad = h;
  bad[11] ^= 1;
  EXPECT_FALSE(ipv4_header_checksum_ok(bad));
}

// The whole frame for a 5-byte payload, computed byte by byte by an independent Python script
// (struct.pack and RFC 1071 folding), so a shared mistake in our own checksum helpers shows.
TEST(UdpFrame, MatchesAnIndependentlyComputedFrame) {
  const std::vector<std::uint8_t> expected{0x02, 0x00, 0xc0, 0xa8, 0x01, 0x66, 0x02, 0x00, 0xc0, 0xa8, 0x01, 0xc8,
                                           0x08, 0x00, 0x45, 0x00, 0x00, 0x21, 0x12, 0x34, 0x00, 0x00, 0x40, 0x11,
                                           0xe4, 0x19, 0xc0, 0xa8, 0x01, 0xc8, 0xc0, 0xa8, 0x01, 0x66, 0x1a, 0x2b,
                                           0x1a, 0x2b, 0x00, 0x0d, 0x08, 0x2b, 0x61, 0x72, 0x6d, 0x61, 0x70};
  const std::vector<std::uint8_t> payload{'a', 'r', 'm', 'a', 'p'};
  EXPECT_EQ(build_udp_frame(kLidarH, kHost, payload, 0x1234), expected);
}

TEST(UdpFrame, ParseInvertsBuildAndChecksumsVerify) {
  for (std::size_t n : {0UL, 1UL, 2UL, 17UL, 1248UL, kMaxUdpPayload}) {
    const auto payload = payload_of(n);
    const auto f = build_udp_frame(kLidarH, UdpEndpoint{{255, 255, 255, 255}, 7788}, payload, 7);
    const UdpView v = parse_ok(f);
    EXPECT_EQ(v.src, kLidarH);
    EXPECT_EQ(v.dst, (UdpEndpoint{{255, 255, 255, 255}, 7788}));
    EXPECT_EQ(v.ip_id, 7);
    EXPECT_EQ(v.ttl, 64);
    EXPECT_FALSE(v.vlan_id.has_value());
    EXPECT_TRUE(std::equal(v.payload.begin(), v.payload.end(), payload.begin(), payload.end()));
    EXPECT_TRUE(ipv4_header_checksum_ok(v.ip_header));
    EXPECT_TRUE(udp_checksum_ok(v)) << n;
  }
}

TEST(UdpFrame, ChecksumsDetectAFlippedBit) {
  auto f = build_udp_frame(kLidarH, kHost, payload_of(100), 1);
  f[60] ^= 0x10;  // payload
  UdpView v = parse_ok(f);
  EXPECT_TRUE(ipv4_header_checksum_ok(v.ip_header));
  EXPECT_FALSE(udp_checksum_ok(v));
  f[60] ^= 0x10;
  f[22] ^= 0x01;  // TTL
  v = parse_ok(f);
  EXPECT_FALSE(ipv4_header_checksum_ok(v.ip_header));
}

TEST(UdpFrame, ExplicitMacsAndTtl) {
  UdpFrameOptions o;
  o.src_mac = MacAddress{0x40, 0x2c, 0x76, 0x8c, 0x6f, 0x28};  // the RS16's MAC from its DIFOP
  o.ttl = 1;
  const auto f = build_udp_frame(kLidarH, kHost, payload_of(4), 0, o);
  EXPECT_EQ(f[6], 0x40);
  EXPECT_EQ(f[11], 0x28);
  EXPECT_EQ(f[0], 0x02);  // dst still derived
  EXPECT_EQ(parse_ok(f).ttl, 1);
}

TEST(UdpFrame, BuildIntoReusesCapacity) {
  std::vector<std::uint8_t> out;
  build_udp_frame_into(out, kLidarH, kHost, payload_of(1248), 0);
  const auto* p = out.data();
  build_udp_frame_into(out, kLidarH, kHost, payload_of(100), 1);
  EXPECT_EQ(out.data(), p);
  EXPECT_EQ(out.size(), 142U);
  EXPECT_THROW(build_udp_frame(kLidarH, kHost, payload_of(kMaxUdpPayload + 1), 0), std::length_error);
}

std::vector<std::uint8_t> with_vlan(const std::vector<std::uint8_t>& f, std::uint16_t tpid, std::uint16_t tci) {
  std::vector<std::uint8_t> out(f.begin(), f.begin() + 12);
  out.push_back(static_cast<std::uint8_t>(tpid >> 8));
  out.push_back(static_cast<std::uint8_t>(tpid));
  out.push_back(static_cast<std::uint8_t>(tci >> 8));
  out.push_back(static_cast<std::uint8_t>(tci));
  out.insert(out.end(), f.begin() + 12, f.end());
  return out;
}

TEST(UdpFrame, VlanTaggedFrames) {
  const auto f = build_udp_frame(kLidarH, kHost, payload_of(10), 0);
  const auto one = with_vlan(f, 0x8100, 0x2064);  // PCP 1, VID 100
  UdpView v = parse_ok(one);
  EXPECT_EQ(v.vlan_id, 100);
  EXPECT_EQ(v.payload.size(), 10U);
  const auto two = with_vlan(with_vlan(f, 0x8100, 5), 0x88A8, 7);  // QinQ
  v = parse_ok(two);
  EXPECT_EQ(v.vlan_id, 7);
  EXPECT_EQ(v.src, kLidarH);
  EXPECT_EQ(reject_reason(with_vlan(two, 0x8100, 9)), "more than two VLAN tags");
}

TEST(UdpFrame, RawAndLinuxCookedLinktypes) {
  const auto f = build_udp_frame(kLidarH, kHost, payload_of(33), 0);
  const std::vector<std::uint8_t> ip(f.begin() + 14, f.end());
  EXPECT_EQ(parse_ok(ip, kLinktypeRaw).payload.size(), 33U);
  EXPECT_EQ(parse_ok(ip, kLinktypeIpv4).src, kLidarH);
  std::vector<std::uint8_t> sll(16, 0);
  sll[14] = 0x08;
  sll[15] = 0x00;
  sll.insert(sll.end(), ip.begin(), ip.end());
  EXPECT_EQ(parse_ok(sll, kLinktypeLinuxSll).dst, kHost);
  std::vector<std::uint8_t> sll2(20, 0);
  sll2[0] = 0x08;
  sll2.insert(sll2.end(), ip.begin(), ip.end());
  EXPECT_EQ(parse_ok(sll2, kLinktypeLinuxSll2).payload.size(), 33U);
  EXPECT_EQ(reject_reason(ip, 147), "unsupported link type");
}

TEST(UdpFrame, EthernetPaddingAfterTheDatagramIsIgnored) {
  auto f = build_udp_frame(kLidarH, kHost, payload_of(2), 0);
  f.resize(60, 0);  // minimum Ethernet frame without FCS
  const UdpView v = parse_ok(f);
  EXPECT_EQ(v.payload.size(), 2U);
  EXPECT_TRUE(udp_checksum_ok(v));
}

TEST(UdpFrame, RejectsWithAReason) {
  const auto good = build_udp_frame(kLidarH, kHost, payload_of(20), 0);
  auto mutate = [&](std::size_t at, std::uint8_t value) {
    auto f = good;
    f[at] = value;
    return reject_reason(f);
  };
  EXPECT_EQ(reject_reason(std::span(good).first(10)), "truncated Ethernet header");
  EXPECT_EQ(reject_reason(std::span(good).first(30)), "truncated IPv4 header");
  EXPECT_EQ(reject_reason(std::span(good).first(50)), "truncated IPv4 datagram (shorter than its total length)");
  EXPECT_EQ(mutate(12, 0x86), "not IPv4 (other ethertype)");
  EXPECT_EQ(mutate(14, 0x65), "not IPv4 (IP version is not 4)");
  EXPECT_EQ(mutate(14, 0x44), "IPv4 header length (IHL) below 5 words");
  EXPECT_EQ(mutate(14, 0x4F), "truncated IPv4 options");
  EXPECT_EQ(mutate(23, 6), "not UDP (other IP protocol)");
  EXPECT_EQ(mutate(20, 0x20), "IPv4 fragment (more-fragments flag or non-zero offset): not reassembled");
  EXPECT_EQ(mutate(21, 0x01), "IPv4 fragment (more-fragments flag or non-zero offset): not reassembled");
  EXPECT_EQ(mutate(20, 0x40), "accepted");  // DF alone is not a fragment
  {
    auto f = good;
    store_be16(f.data() + 16, 19);
    EXPECT_EQ(reject_reason(f), "IPv4 total length shorter than its header");
    store_be16(f.data() + 16, 24);
    EXPECT_EQ(reject_reason(f), "truncated UDP header");
  }
  {
    auto f = good;
    store_be16(f.data() + 38, 7);
    EXPECT_EQ(reject_reason(f), "UDP length below 8");
    store_be16(f.data() + 38, 29);
    EXPECT_EQ(reject_reason(f), "UDP length exceeds the IPv4 payload");
  }
  UdpView v;
  EXPECT_FALSE(parse_udp_frame({}, kLinktypeEthernet, v, nullptr));  // why may be null
}

TEST(UdpFrame, RandomFramesNeverCrash) {
  std::mt19937_64 rng(7);
  const auto good = build_udp_frame(kLidarH, kHost, payload_of(64), 0);
  int accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    std::vector<std::uint8_t> f;
    if (i % 2 == 0) {
      f = test::random_bytes(rng, rng() % 128);
    } else {
      f = good;  // mostly valid frames with a few random bytes changed and a random length
      for (int k = 0; k < 3; ++k) f[rng() % f.size()] = static_cast<std::uint8_t>(rng());
      if (rng() % 2 == 0) f.resize(rng() % (f.size() + 1));
    }
    UdpView v;
    const char* why = nullptr;
    const std::uint32_t lt =
        i % 2 == 1 ? kLinktypeEthernet : std::array<std::uint32_t, 5>{1, 101, 113, 228, 276}[rng() % 5];
    if (parse_udp_frame(f, lt, v, &why)) {
      ++accepted;
      ASSERT_GE(v.payload.data(), f.data());
      ASSERT_LE(v.payload.data() + v.payload.size(), f.data() + f.size());
      (void)udp_checksum_ok(v);
    } else {
      ASSERT_NE(why, nullptr);
    }
  }
  EXPECT_GT(accepted, 100);
}

TEST(Ipv4Text, FormatAndParse) {
  EXPECT_EQ(format_ipv4({192, 168, 1, 200}), "192.168.1.200");
  EXPECT_EQ(format_ipv4({0, 0, 0, 0}), "0.0.0.0");
  EXPECT_EQ(format_endpoint(kLidarH), "192.168.1.200:6699");
  Ipv4Address ip{};
  ASSERT_TRUE(parse_ipv4("192.168.1.102", ip));
  EXPECT_EQ(ip, (Ipv4Address{192, 168, 1, 102}));
  ASSERT_TRUE(parse_ipv4("255.255.255.255", ip));
  EXPECT_EQ(ip, (Ipv4Address{255, 255, 255, 255}));
  ip = {9, 9, 9, 9};
  for (const char* bad : {"", "1.2.3", "1.2.3.4.5", "256.1.1.1", "1.2.3.04", "010.1.1.1", "1..2.3", " 1.2.3.4",
                          "1.2.3.4 ", "a.b.c.d", "1.2.3.-4", "1.2.3.4/24", "1234.1.1.1"}) {
    EXPECT_FALSE(parse_ipv4(bad, ip)) << bad;
  }
  EXPECT_EQ(ip, (Ipv4Address{9, 9, 9, 9}));  // untouched on failure
}

// tshark recomputes both checksums independently; "1" is Wireshark's checksum status "Good".
TEST(UdpFrame, WiresharkAgreesOnChecksumsAndFields) {
  if (!test::have_program("tshark")) GTEST_SKIP() << "tshark not installed (apt-get install -y tshark)";
  test::TempDir dir;
  const std::string path = dir.path("frames.pcap");
  {
    PcapWriter w(path);
    for (std::size_t n : {0UL, 1UL, 1248UL, 1249UL}) {
      w.write(1'700'000'000'000'000'000 + static_cast<HostNs>(n),
              build_udp_frame(kLidarH, kHost, payload_of(n), static_cast<std::uint16_t>(n)));
    }
  }
  std::string out;
  const int rc = test::run_command(
      "tshark -r '" + path +
          "' -o ip.check_checksum:TRUE -o udp.check_checksum:TRUE -T fields "
          "-e ip.src -e ip.dst -e udp.srcport -e udp.length -e ip.checksum.status -e udp.checksum.status 2>/dev/null",
      out);
  ASSERT_EQ(rc, 0);
  EXPECT_EQ(out,
            "192.168.1.200\t192.168.1.102\t6699\t8\t1\t1\n"
            "192.168.1.200\t192.168.1.102\t6699\t9\t1\t1\n"
            "192.168.1.200\t192.168.1.102\t6699\t1256\t1\t1\n"
            "192.168.1.200\t192.168.1.102\t6699\t1257\t1\t1\n");
}

// The real RS16 capture: every frame parses, addresses and ports match its SOURCE.md.
TEST(UdpFrame, RealRs16CaptureParses) {
  ARMAP_REQUIRE_SHARED(path, "rs16-washing-house/rs16_washing_house.pcap");
  PcapReader r(path);
  PcapRecord rec;
  std::size_t msop = 0, difop = 0;
  while (r.next(rec)) {
    UdpView v;
    const char* why = nullptr;
    ASSERT_TRUE(parse_udp_frame(rec.data, r.linktype(), v, &why)) << why;
    EXPECT_EQ(format_ipv4(v.src.ip), "192.168.1.200");
    EXPECT_EQ(v.payload.size(), 1248U);
    EXPECT_TRUE(ipv4_header_checksum_ok(v.ip_header));
    if (v.dst.port == 2244) ++msop;
    if (v.dst.port == 7788) ++difop;
  }
  EXPECT_EQ(msop, 3000U);
  EXPECT_EQ(difop, 40U);
}

}  // namespace
}  // namespace armap::io
