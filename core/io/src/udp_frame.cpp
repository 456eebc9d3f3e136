#include "armap/io/udp_frame.hpp"

#include <cstring>
#include <stdexcept>

#include "armap/io/byte_order.hpp"
#include "armap/io/pcap_format.hpp"

namespace armap::io {

namespace {

constexpr std::uint16_t kEthertypeIpv4 = 0x0800;
constexpr std::uint16_t kEthertypeVlan = 0x8100;
constexpr std::uint16_t kEthertypeQinQ = 0x88A8;
constexpr std::uint8_t kProtocolUdp = 17;

// Sum of the UDP pseudo header (RFC 768): addresses, protocol, UDP length.
std::uint32_t pseudo_header_sum(const std::uint8_t* src_ip, const std::uint8_t* dst_ip, std::size_t udp_len) {
  std::uint32_t sum = 0;
  sum += load_be16(src_ip) + load_be16(src_ip + 2);
  sum += load_be16(dst_ip) + load_be16(dst_ip + 2);
  sum += kProtocolUdp;
  sum += static_cast<std::uint32_t>(udp_len);
  return sum;
}

bool reject(const char** why, const char* reason) {
  if (why != nullptr) *why = reason;
  return false;
}

}  // namespace

MacAddress mac_from_ipv4(const Ipv4Address& ip) { return {0x02, 0x00, ip[0], ip[1], ip[2], ip[3]}; }

std::uint16_t internet_checksum_sum(std::span<const std::uint8_t> bytes, std::uint32_t initial) {
  std::uint64_t sum = initial;
  std::size_t i = 0;
  for (; i + 1 < bytes.size(); i += 2) sum += load_be16(bytes.data() + i);
  if (i < bytes.size()) sum += static_cast<std::uint32_t>(bytes[i]) << 8;  // odd length: pad with zero
  while ((sum >> 16) != 0) sum = (sum & 0xFFFFU) + (sum >> 16);
  return static_cast<std::uint16_t>(sum);
}

void build_udp_frame_into(std::vector<std::uint8_t>& out, const UdpEndpoint& src, const UdpEndpoint& dst,
                          std::span<const std::uint8_t> payload, std::uint16_t ip_id, const UdpFrameOptions& options) {
  if (payload.size() > kMaxUdpPayload) {
    throw std::length_error("build_udp_frame: payload of " + std::to_string(payload.size()) +
                            " bytes exceeds the IPv4 maximum of 65507");
  }
  out.resize(kUdpFrameOverhead + payload.size());
  std::uint8_t* f = out.data();
  const MacAddress dst_mac = options.dst_mac.value_or(mac_from_ipv4(dst.ip));
  const MacAddress src_mac = options.src_mac.value_or(mac_from_ipv4(src.ip));
  std::memcpy(f, dst_mac.data(), 6);
  std::memcpy(f + 6, src_mac.data(), 6);
  store_be16(f + 12, kEthertypeIpv4);

  std::uint8_t* ip = f + kEthernetHeaderSize;
  const auto udp_len = static_cast<std::uint16_t>(kUdpHeaderSize + payload.size());
  ip[0] = 0x45;  // version 4, IHL 5 words
  ip[1] = 0;     // DSCP/ECN
  store_be16(ip + 2, static_cast<std::uint16_t>(kIpv4HeaderSize + udp_len));
  store_be16(ip + 4, ip_id);
  store_be16(ip + 6, 0);  // no flags, offset 0: the lidars do not set DF
  ip[8] = options.ttl;
  ip[9] = kProtocolUdp;
  store_be16(ip + 10, 0);
  std::memcpy(ip + 12, src.ip.data(), 4);
  std::memcpy(ip + 16, dst.ip.data(), 4);
  store_be16(ip + 10, static_cast<std::uint16_t>(~internet_checksum_sum({ip, kIpv4HeaderSize})));

  std::uint8_t* udp = ip + kIpv4HeaderSize;
  store_be16(udp, src.port);
  store_be16(udp + 2, dst.port);
  store_be16(udp + 4, udp_len);
  store_be16(udp + 6, 0);
  if (!payload.empty()) std::memcpy(udp + kUdpHeaderSize, payload.data(), payload.size());
  const std::uint32_t pseudo = pseudo_header_sum(ip + 12, ip + 16, udp_len);
  auto csum = static_cast<std::uint16_t>(~internet_checksum_sum({udp, udp_len}, pseudo));
  if (csum == 0) csum = 0xFFFF;  // RFC 768: a computed 0 is sent as all ones; 0 means "none"
  store_be16(udp + 6, csum);
}

std::vector<std::uint8_t> build_udp_frame(const UdpEndpoint& src, const UdpEndpoint& dst,
                                          std::span<const std::uint8_t> payload, std::uint16_t ip_id,
                                          const UdpFrameOptions& options) {
  std::vector<std::uint8_t> out;
  build_udp_frame_into(out, src, dst, payload, ip_id, options);
  return out;
}

bool parse_udp_frame(std::span<const std::uint8_t> frame, std::uint32_t linktype, UdpView& out, const char** why) {
  const std::uint8_t* p = frame.data();
  std::size_t n = frame.size();
  out.vlan_id.reset();
  auto skip = [&](std::size_t k) {
    p += k;
    n -= k;
  };

  switch (linktype) {
    case kLinktypeEthernet: {
      if (n < kEthernetHeaderSize) return reject(why, "truncated Ethernet header");
      std::uint16_t ethertype = load_be16(p + 12);
      skip(kEthernetHeaderSize);
      for (int tags = 0; ethertype == kEthertypeVlan || ethertype == kEthertypeQinQ; ++tags) {
        if (tags == 2) return reject(why, "more than two VLAN tags");
        if (n < 4) return reject(why, "truncated VLAN tag");
        if (!out.vlan_id) out.vlan_id = static_cast<std::uint16_t>(load_be16(p) & 0x0FFFU);
        ethertype = load_be16(p + 2);
        skip(4);
      }
      if (ethertype != kEthertypeIpv4) return reject(why, "not IPv4 (other ethertype)");
      break;
    }
    case kLinktypeRaw:
    case kLinktypeIpv4:
      break;
    case kLinktypeLinuxSll:
      if (n < 16) return reject(why, "truncated Linux cooked (SLL) header");
      if (load_be16(p + 14) != kEthertypeIpv4) return reject(why, "not IPv4 (other SLL protocol)");
      skip(16);
      break;
    case kLinktypeLinuxSll2:
      if (n < 20) return reject(why, "truncated Linux cooked v2 (SLL2) header");
      if (load_be16(p) != kEthertypeIpv4) return reject(why, "not IPv4 (other SLL2 protocol)");
      skip(20);
      break;
    default:
      return reject(why, "unsupported link type");
  }

  if (n < kIpv4HeaderSize) return reject(why, "truncated IPv4 header");
  if ((p[0] >> 4) != 4) return reject(why, "not IPv4 (IP version is not 4)");
  const std::size_t ihl = static_cast<std::size_t>(p[0] & 0x0F) * 4;
  if (ihl < kIpv4HeaderSize) return reject(why, "IPv4 header length (IHL) below 5 words");
  if (ihl > n) return reject(why, "truncated IPv4 options");
  const std::size_t total = load_be16(p + 2);
  if (total < ihl) return reject(why, "IPv4 total length shorter than its header");
  // A capture cut by the snaplen ends early; Ethernet padding of short frames may follow `total`.
  if (total > n) return reject(why, "truncated IPv4 datagram (shorter than its total length)");
  const std::uint16_t frag = load_be16(p + 6);
  if ((frag & 0x2000U) != 0 || (frag & 0x1FFFU) != 0) {
    return reject(why, "IPv4 fragment (more-fragments flag or non-zero offset): not reassembled");
  }
  if (p[9] != kProtocolUdp) return reject(why, "not UDP (other IP protocol)");

  const std::uint8_t* udp = p + ihl;
  const std::size_t ip_payload = total - ihl;
  if (ip_payload < kUdpHeaderSize) return reject(why, "truncated UDP header");
  const std::size_t udp_len = load_be16(udp + 4);
  if (udp_len < kUdpHeaderSize) return reject(why, "UDP length below 8");
  if (udp_len > ip_payload) return reject(why, "UDP length exceeds the IPv4 payload");

  std::memcpy(out.src.ip.data(), p + 12, 4);
  std::memcpy(out.dst.ip.data(), p + 16, 4);
  out.src.port = load_be16(udp);
  out.dst.port = load_be16(udp + 2);
  out.ip_id = load_be16(p + 4);
  out.ttl = p[8];
  out.ip_header = {p, ihl};
  out.udp_segment = {udp, udp_len};
  out.payload = {udp + kUdpHeaderSize, udp_len - kUdpHeaderSize};
  if (why != nullptr) *why = nullptr;
  return true;
}

bool ipv4_header_checksum_ok(std::span<const std::uint8_t> ip_header) {
  return ip_header.size() >= kIpv4HeaderSize && internet_checksum_sum(ip_header) == 0xFFFF;
}

bool udp_checksum_ok(const UdpView& view) {
  if (view.udp_segment.size() < kUdpHeaderSize || view.ip_header.size() < kIpv4HeaderSize) return false;
  if (load_be16(view.udp_segment.data() + 6) == 0) return true;
  const std::uint32_t pseudo =
      pseudo_header_sum(view.ip_header.data() + 12, view.ip_header.data() + 16, view.udp_segment.size());
  return internet_checksum_sum(view.udp_segment, pseudo) == 0xFFFF;
}

std::string format_ipv4(const Ipv4Address& ip) {
  std::string s;
  for (std::size_t i = 0; i < 4; ++i) {
    if (i != 0) s.push_back('.');
    s += std::to_string(ip[i]);
  }
  return s;
}

std::string format_endpoint(const UdpEndpoint& endpoint) {
  return format_ipv4(endpoint.ip) + ":" + std::to_string(endpoint.port);
}

bool parse_ipv4(std::string_view text, Ipv4Address& out) {
  Ipv4Address ip{};
  std::size_t i = 0;
  for (std::size_t octet = 0; octet < 4; ++octet) {
    if (octet != 0) {
      if (i >= text.size() || text[i] != '.') return false;
      ++i;
    }
    const std::size_t start = i;
    unsigned value = 0;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9' && i - start < 3) {
      value = value * 10 + static_cast<unsigned>(text[i] - '0');
      ++i;
    }
    const std::size_t digits = i - start;
    if (digits == 0 || value > 255 || (digits > 1 && text[start] == '0')) return false;
    ip[octet] = static_cast<std::uint8_t>(value);
  }
  if (i != text.size()) return false;
  out = ip;
  return true;
}

}  // namespace armap::io
