// Ethernet II / IPv4 / UDP frames: built for lidar.pcap (the simulator and the recorder store every
// lidar datagram as the frame it would have been on the wire) and parsed back by the replayer and
// the decoders' pcap PacketSource.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace armap::io {

using Ipv4Address = std::array<std::uint8_t, 4>;
using MacAddress = std::array<std::uint8_t, 6>;

struct UdpEndpoint {
  Ipv4Address ip{};
  std::uint16_t port = 0;
  friend bool operator==(const UdpEndpoint&, const UdpEndpoint&) = default;
};

inline constexpr std::size_t kEthernetHeaderSize = 14;
inline constexpr std::size_t kIpv4HeaderSize = 20;  // without options, as built here
inline constexpr std::size_t kUdpHeaderSize = 8;
inline constexpr std::size_t kUdpFrameOverhead = kEthernetHeaderSize + kIpv4HeaderSize + kUdpHeaderSize;
inline constexpr std::size_t kMaxUdpPayload = 65535 - kIpv4HeaderSize - kUdpHeaderSize;

// 02:00:a:b:c:d for a.b.c.d: locally administered (bit 1 of the first octet) and unicast (bit 0
// clear), so it never collides with a vendor MAC and stays the same across runs.
MacAddress mac_from_ipv4(const Ipv4Address& ip);

struct UdpFrameOptions {
  std::optional<MacAddress> src_mac;  // default: mac_from_ipv4(src.ip)
  std::optional<MacAddress> dst_mac;  // default: mac_from_ipv4(dst.ip)
  std::uint8_t ttl = 64;
};

// A 14 + 20 + 8 + payload byte Ethernet II frame with valid IPv4 header and UDP checksums.
// Throws std::length_error for payloads over kMaxUdpPayload.
std::vector<std::uint8_t> build_udp_frame(const UdpEndpoint& src, const UdpEndpoint& dst,
                                          std::span<const std::uint8_t> payload, std::uint16_t ip_id,
                                          const UdpFrameOptions& options = {});
// The same into `out` (resized, capacity reused): the simulator emits ~1500 frames/s.
void build_udp_frame_into(std::vector<std::uint8_t>& out, const UdpEndpoint& src, const UdpEndpoint& dst,
                          std::span<const std::uint8_t> payload, std::uint16_t ip_id,
                          const UdpFrameOptions& options = {});

// Views into the parsed frame; valid as long as the frame's bytes are.
struct UdpView {
  UdpEndpoint src;
  UdpEndpoint dst;
  std::span<const std::uint8_t> payload;
  std::span<const std::uint8_t> ip_header;    // with options, for ipv4_header_checksum_ok()
  std::span<const std::uint8_t> udp_segment;  // UDP header + payload, for udp_checksum_ok()
  std::uint16_t ip_id = 0;
  std::uint8_t ttl = 0;
  std::optional<std::uint16_t> vlan_id;  // outermost 802.1Q tag, if any
};

// Accepts linktypes ETHERNET (1, with up to two 802.1Q/802.1ad tags), RAW (101), IPV4 (228),
// LINUX_SLL (113) and LINUX_SLL2 (276). Returns false with a static reason in *why (if not null)
// for anything that is not one whole IPv4/UDP datagram: other protocols, bad header fields,
// truncation, and fragments (not reassembled: lidars never fragment, so a fragment means a
// foreign packet or a misconfigured MTU). Checksums are not required to be valid, because frames
// captured on the sending host carry checksums its NIC had not computed yet.
bool parse_udp_frame(std::span<const std::uint8_t> frame, std::uint32_t linktype, UdpView& out, const char** why);

// RFC 1071 ones' complement sum folded to 16 bits, not inverted.
std::uint16_t internet_checksum_sum(std::span<const std::uint8_t> bytes, std::uint32_t initial = 0);
bool ipv4_header_checksum_ok(std::span<const std::uint8_t> ip_header);
// True also for checksum 0 ("not computed", allowed for UDP over IPv4).
bool udp_checksum_ok(const UdpView& view);

std::string format_ipv4(const Ipv4Address& ip);
// "192.168.1.200:6699"
std::string format_endpoint(const UdpEndpoint& endpoint);
// Strict dotted quad: four decimal octets 0..255, no leading zeros (inet_aton would read "010" as
// octal 8, a classic source of wrong addresses), nothing else.
bool parse_ipv4(std::string_view text, Ipv4Address& out);

}  // namespace armap::io
