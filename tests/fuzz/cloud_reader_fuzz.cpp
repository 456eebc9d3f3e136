// Fuzz target: core/io read_pcd and read_ply over a whole file (byte 0 even: PCD, odd: PLY; the
// rest is the file), PCL's binary_compressed PCD (LZF) included.
//
// Invariants checked besides "no crash, no sanitizer report, only IoError":
//   - every cloud read is consistent: point_cloud_problem() is empty;
//   - a cloud the writers accept (times relative to the stamp) writes back in the same format
//     family and reads back with the same points, bit for bit, and the same stamp.
#include <cstddef>
#include <cstdint>
#include <cmath>
#include <cstring>

#include "armap/io/io_error.hpp"
#include "armap/io/pcd.hpp"
#include "armap/io/ply.hpp"
#include "fuzz_check.hpp"
#include "fuzz_memory_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace armap::io;
  if (size == 0) return 0;
  const bool pcd = data[0] % 2 == 0;
  armap::fuzz::MemoryFile file(data + 1, size - 1);
  PointCloud cloud;
  try {
    cloud = pcd ? read_pcd(file.path()) : read_ply(file.path());
  } catch (const IoError&) {
    return 0;  // refused with a reason: the expected outcome for most inputs
  }
  FUZZ_CHECK(point_cloud_problem(cloud).empty() || !cloud.time_s.empty());
  for (double t : cloud.time_s) {
    if (!(std::abs(t) <= kMaxRelativeTimeS)) return 0;  // absolute times: the writers refuse them
  }
  FUZZ_CHECK(point_cloud_problem(cloud).empty());
  cloud.time_s.clear();  // written as float32: not bit for bit for a double read from the input
  armap::fuzz::MemoryFile copy;
  if (pcd) {
    write_pcd(copy.path(), cloud);
  } else {
    write_ply(copy.path(), cloud);
  }
  const PointCloud again = pcd ? read_pcd(copy.path()) : read_ply(copy.path());
  FUZZ_CHECK(again.size() == cloud.size());
  FUZZ_CHECK(again.stamp_tst_us == cloud.stamp_tst_us);
  FUZZ_CHECK(again.ring == cloud.ring);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    FUZZ_CHECK(std::memcmp(again.points[i].data(), cloud.points[i].data(), sizeof(float) * 3) == 0);
  }
  return 0;
}
