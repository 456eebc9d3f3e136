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

inline constexpr ScalarType kScalarTypes[] = {ScalarType::kI8,  ScalarType::kU8,  ScalarType::kI16, ScalarType::kU16,
                                              ScalarType::kI32, ScalarType::kU32, ScalarType::kI64, ScalarType::kU64,
                                              ScalarType::kF32, ScalarType::kF64};

// PCD's TYPE letter (PCL's PCD v0.7 format): F floating point, I signed, U unsigned integer; the
// SIZE field says how wide.
constexpr char pcd_type_letter(ScalarType t) {
  switch (t) {
    case ScalarType::kF32:
    case ScalarType::kF64:
      return 'F';
    case ScalarType::kI8:
    case ScalarType::kI16:
    case ScalarType::kI32:
    case ScalarType::kI64:
      return 'I';
    case ScalarType::kU8:
    case ScalarType::kU16:
    case ScalarType::kU32:
    case ScalarType::kU64:
      return 'U';
  }
  return '?';
}

// PLY's type names: the original name and the sized alias. PLY has no 64-bit integers.
struct PlyTypeName {
  std::string_view name;
  std::string_view alias;
  ScalarType type;
};
inline constexpr PlyTypeName kPlyTypeNames[] = {
    {"char", "int8", ScalarType::kI8},      {"uchar", "uint8", ScalarType::kU8},
    {"short", "int16", ScalarType::kI16},   {"ushort", "uint16", ScalarType::kU16},
    {"int", "int32", ScalarType::kI32},     {"uint", "uint32", ScalarType::kU32},
    {"float", "float32", ScalarType::kF32}, {"double", "float64", ScalarType::kF64},
};

// The name we write for t ("" for the 64-bit integers, which PLY cannot declare): the sized alias
// for integers (Open3D 0.16's tensor reader skips a "ushort" property as an "unsupported datatype"
// but reads "uint16"), the original name for floats (what every reader knows). PCL, CloudCompare
// and rply-based readers take both spellings.
constexpr std::string_view ply_type_name(ScalarType t) {
  for (const PlyTypeName& n : kPlyTypeNames) {
    if (n.type == t) return scalar_is_float(t) ? n.name : n.alias;
  }
  return {};
}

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
