// Constants of the classic libpcap file format (draft-ietf-opsawg-pcap), shared by the reader,
// the writer and the frame parser.
#pragma once

#include <cstddef>
#include <cstdint>

namespace armap::io {

// Magic numbers as read little-endian from the first four bytes.
inline constexpr std::uint32_t kPcapMagicMicro = 0xA1B2C3D4U;
inline constexpr std::uint32_t kPcapMagicNano = 0xA1B23C4DU;
inline constexpr std::uint32_t kPcapMagicMicroSwapped = 0xD4C3B2A1U;
inline constexpr std::uint32_t kPcapMagicNanoSwapped = 0x4D3CB2A1U;
inline constexpr std::uint32_t kPcapngMagic = 0x0A0D0D0AU;  // only to name it in the error

inline constexpr std::size_t kPcapGlobalHeaderSize = 24;
inline constexpr std::size_t kPcapRecordHeaderSize = 16;

// libpcap's own ceiling (MAXIMUM_SNAPLEN): no record in any file it writes is larger, and a bigger
// caplen is how a corrupt or desynchronised record header shows itself.
inline constexpr std::uint32_t kPcapMaxSnaplen = 262144;

inline constexpr std::uint32_t kLinktypeEthernet = 1;
inline constexpr std::uint32_t kLinktypeRaw = 101;       // bare IPv4/IPv6
inline constexpr std::uint32_t kLinktypeLinuxSll = 113;  // "any" interface captures
inline constexpr std::uint32_t kLinktypeIpv4 = 228;
inline constexpr std::uint32_t kLinktypeLinuxSll2 = 276;

}  // namespace armap::io
