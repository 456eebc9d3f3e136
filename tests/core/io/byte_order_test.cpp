#include "armap/io/byte_order.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

namespace armap::io {
namespace {

TEST(ByteOrder, LoadsMatchTheDefinitionOfEachByteOrder) {
  const std::array<std::uint8_t, 8> b{0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08};
  EXPECT_EQ(load_le16(b.data()), 0x0201);
  EXPECT_EQ(load_be16(b.data()), 0x0102);
  EXPECT_EQ(load_le32(b.data()), 0x04030201U);
  EXPECT_EQ(load_be24(b.data()), 0x010203U);
  EXPECT_EQ(load_be32(b.data()), 0x01020304U);
  EXPECT_EQ(load_le64(b.data()), 0x0807060504030201ULL);
  EXPECT_EQ(load_be64(b.data()), 0x0102030405060708ULL);
}

TEST(ByteOrder, HighBitsDoNotSignExtend) {
  const std::array<std::uint8_t, 8> b{0xFF, 0xFE, 0xFD, 0xFC, 0xFB, 0xFA, 0xF9, 0xF8};
  EXPECT_EQ(load_le16(b.data()), 0xFEFF);
  EXPECT_EQ(load_be24(b.data()), 0xFFFEFDU);
  EXPECT_EQ(load_be32(b.data()), 0xFFFEFDFCU);
  EXPECT_EQ(load_le64(b.data()), 0xF8F9FAFBFCFDFEFFULL);
}

TEST(ByteOrder, StoresInvertLoadsAtUnalignedAddresses) {
  std::array<std::uint8_t, 17> buf{};
  store_le64(buf.data() + 1, 0x1122334455667788ULL);
  EXPECT_EQ(buf[1], 0x88);
  EXPECT_EQ(buf[8], 0x11);
  EXPECT_EQ(load_le64(buf.data() + 1), 0x1122334455667788ULL);
  store_be32(buf.data() + 9, 0xA1B2C3D4U);
  EXPECT_EQ(buf[9], 0xA1);
  EXPECT_EQ(load_be32(buf.data() + 9), 0xA1B2C3D4U);
  store_be24(buf.data() + 1, 0xFFA1B2C3U);  // only the low 24 bits are stored
  EXPECT_EQ(buf[1], 0xA1);
  EXPECT_EQ(buf[3], 0xC3);
  EXPECT_EQ(buf[4], 0x55);  // untouched: the fourth byte of the le64 above
  EXPECT_EQ(load_be24(buf.data() + 1), 0xA1B2C3U);
  store_be16(buf.data() + 13, 0xBEEF);
  store_le16(buf.data() + 15, 0xBEEF);
  EXPECT_EQ(buf[13], 0xBE);
  EXPECT_EQ(buf[15], 0xEF);
}

TEST(ByteOrder, FloatsTravelAsIeeeBitPatterns) {
  std::array<std::uint8_t, 8> b{};
  store_be_f32(b.data(), 1.0f);
  EXPECT_EQ(load_be32(b.data()), 0x3F800000U);  // IEEE-754 single 1.0
  EXPECT_EQ(load_be_f32(b.data()), 1.0f);
  store_le_f64(b.data(), -2.5);
  EXPECT_EQ(load_le64(b.data()), 0xC004000000000000ULL);
  EXPECT_EQ(load_le_f64(b.data()), -2.5);
  store_le_f32(b.data(), std::numeric_limits<float>::quiet_NaN());
  EXPECT_TRUE(std::isnan(load_le_f32(b.data())));
  store_be_f64(b.data(), -0.0);
  EXPECT_TRUE(std::signbit(load_be_f64(b.data())));
}

TEST(ByteOrder, Byteswap) {
  EXPECT_EQ(byteswap16(0x1234), 0x3412);
  EXPECT_EQ(byteswap32(0xA1B2C3D4U), 0xD4C3B2A1U);
  static_assert(load_be16(std::array<std::uint8_t, 2>{0xAB, 0xCD}.data()) == 0xABCD);
}

}  // namespace
}  // namespace armap::io
