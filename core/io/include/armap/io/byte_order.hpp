// Fixed-endian loads and stores on raw byte pointers.
//
// Wire formats are read field by field from byte buffers, never by casting to packed structs: that
// is undefined behaviour on misaligned data and silently wrong on the other byte order. Shifts and
// ORs are independent of the host's byte order and compile to a single (possibly byte-swapping)
// load/store with g++ -O2. The caller checks bounds; these functions never do.
#pragma once

#include <bit>
#include <cstdint>

namespace armap::io {

constexpr std::uint16_t load_le16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
constexpr std::uint32_t load_le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
constexpr std::uint64_t load_le64(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(load_le32(p)) | (static_cast<std::uint64_t>(load_le32(p + 4)) << 32);
}
constexpr std::uint16_t load_be16(const std::uint8_t* p) { return static_cast<std::uint16_t>((p[0] << 8) | p[1]); }
// 24-bit fields exist on the wire (RS-16 DIFOP pitch angles, sensors.md §1.5): the low 24 bits.
constexpr std::uint32_t load_be24(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 16) | (static_cast<std::uint32_t>(p[1]) << 8) |
         static_cast<std::uint32_t>(p[2]);
}
constexpr std::uint32_t load_be32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3]);
}
constexpr std::uint64_t load_be64(const std::uint8_t* p) {
  return (static_cast<std::uint64_t>(load_be32(p)) << 32) | static_cast<std::uint64_t>(load_be32(p + 4));
}

constexpr void store_le16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
constexpr void store_le32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
constexpr void store_le64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
constexpr void store_be16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}
constexpr void store_be24(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 3; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * (2 - i)));
}
constexpr void store_be32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * (3 - i)));
}
constexpr void store_be64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * (7 - i)));
}

// IEEE-754 values travel as their bit patterns (bit_cast keeps NaN payloads and signed zeros).
inline float load_le_f32(const std::uint8_t* p) { return std::bit_cast<float>(load_le32(p)); }
inline double load_le_f64(const std::uint8_t* p) { return std::bit_cast<double>(load_le64(p)); }
inline float load_be_f32(const std::uint8_t* p) { return std::bit_cast<float>(load_be32(p)); }
inline double load_be_f64(const std::uint8_t* p) { return std::bit_cast<double>(load_be64(p)); }
inline void store_le_f32(std::uint8_t* p, float v) { store_le32(p, std::bit_cast<std::uint32_t>(v)); }
inline void store_le_f64(std::uint8_t* p, double v) { store_le64(p, std::bit_cast<std::uint64_t>(v)); }
inline void store_be_f32(std::uint8_t* p, float v) { store_be32(p, std::bit_cast<std::uint32_t>(v)); }
inline void store_be_f64(std::uint8_t* p, double v) { store_be64(p, std::bit_cast<std::uint64_t>(v)); }

constexpr std::uint16_t byteswap16(std::uint16_t v) { return static_cast<std::uint16_t>((v >> 8) | (v << 8)); }
constexpr std::uint32_t byteswap32(std::uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0x0000FF00U) | ((v << 8) & 0x00FF0000U) | (v << 24);
}

}  // namespace armap::io
