// Internal: the fixed-size numeric types PLY and PCD files declare per property/field.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "armap/io/byte_order.hpp"

namespace armap::io::detail {

enum class ScalarType : std::uint8_t { kI8, kU8, kI16, kU16, kI32, kU32, kI64, kU64, kF32, kF64 };

constexpr std::size_t scalar_size(ScalarType t) {
  switch (t) {
    case ScalarType::kI8:
    case ScalarType::kU8:
      return 1;
    case ScalarType::kI16:
    case ScalarType::kU16:
      return 2;
    case ScalarType::kI32:
    case ScalarType::kU32:
    case ScalarType::kF32:
      return 4;
    case ScalarType::kI64:
    case ScalarType::kU64:
    case ScalarType::kF64:
      return 8;
  }
  return 0;
}

constexpr bool scalar_is_float(ScalarType t) { return t == ScalarType::kF32 || t == ScalarType::kF64; }

// The value at p as a double (exact for every type but 64-bit integers above 2^53).
inline double load_scalar(ScalarType t, const std::uint8_t* p, bool big_endian) {
  switch (t) {
    case ScalarType::kI8:
      return static_cast<std::int8_t>(p[0]);
    case ScalarType::kU8:
      return p[0];
    case ScalarType::kI16:
      return static_cast<std::int16_t>(big_endian ? load_be16(p) : load_le16(p));
    case ScalarType::kU16:
      return big_endian ? load_be16(p) : load_le16(p);
    case ScalarType::kI32:
      return static_cast<std::int32_t>(big_endian ? load_be32(p) : load_le32(p));
    case ScalarType::kU32:
      return big_endian ? load_be32(p) : load_le32(p);
    case ScalarType::kI64:
      return static_cast<double>(static_cast<std::int64_t>(big_endian ? load_be64(p) : load_le64(p)));
    case ScalarType::kU64:
      return static_cast<double>(big_endian ? load_be64(p) : load_le64(p));
    case ScalarType::kF32:
      return static_cast<double>(big_endian ? load_be_f32(p) : load_le_f32(p));
    case ScalarType::kF64:
      return big_endian ? load_be_f64(p) : load_le_f64(p);
  }
  return 0.0;
}

}  // namespace armap::io::detail
