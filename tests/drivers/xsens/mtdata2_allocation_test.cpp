// Zero heap allocations per message in steady state: framer + MTData2 parser + ImuSample on a
// real capture, counted by replacing the global allocator in this test binary.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "armap/xsens/imu_sample_from_mtdata2.hpp"
#include "armap/xsens/mtdata2_parser.hpp"
#include "armap/io/xbus_framer.hpp"
#include "armap/test/counting_allocator.hpp"

namespace armap::xsens {
namespace {

TEST(Mtdata2Allocation, SteadyStateFramingAndParsingDoNotAllocate) {
  const char* shared = std::getenv("ARMAP_SHARED_DATA");
  const auto path = std::filesystem::path(shared ? shared : "") / "xsens-mtig710-einride" / "4" / "output.bin";
  if (shared == nullptr || !std::filesystem::exists(path)) GTEST_SKIP() << "real capture absent: " << path;
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};

  io::XbusFramer framer;
  io::XbusMessage msg;
  msg.payload.reserve(io::kXbusMaxPayload);
  Mtdata2Values values;
  ImuSample sample;
  std::uint64_t messages = 0;
  std::uint64_t during = 0;
  // Chunks of 64 bytes, as a serial read would deliver them; the first pass warms the buffers.
  for (int pass = 0; pass < 20; ++pass) {
    const std::uint64_t before = ::armap::test::allocation_count();
    for (std::size_t off = 0; off < bytes.size(); off += 64) {
      framer.push(std::span(bytes).subspan(off, std::min<std::size_t>(64, bytes.size() - off)));
      while (framer.next(msg)) {
        const auto r = parse_mtdata2(msg.payload, values);
        ASSERT_TRUE(r.ok());
        imu_sample_from_mtdata2(values, 0, sample, 0);
        ++messages;
      }
    }
    if (pass > 1) during += ::armap::test::allocation_count() - before;
  }
  EXPECT_EQ(messages, 2000u);
  EXPECT_EQ(during, 0u) << "allocations in 1800 steady-state messages";
  // The counter sees allocations at all (so a zero above means something).
  const std::uint64_t before = ::armap::test::allocation_count();
  // A direct call: clang may elide a new-expression or a vector's allocation, never this.
  ::operator delete(::operator new(16));
  EXPECT_GE(::armap::test::allocation_count() - before, 1u);
}

}  // namespace
}  // namespace armap::xsens
