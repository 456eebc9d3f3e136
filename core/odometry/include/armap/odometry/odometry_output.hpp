// The odometry's output folder, what armap-odom writes and the back end reads:
//   trajectory.tum   T_map_base per sweep, TST seconds (what evo and armap-eval read)
//   sweeps.jsonl     one line per sweep: stamp, health, flags, feature counts, registration
//                    figures (matches, rms, eigenvalues, degeneracy), velocity, gyro bias
//   scans/NNNNNN.pcd the de-skewed sweep in base at its stamp (binary PCD: x y z intensity ring t,
//                    t = seconds from the stamp), when scans are kept
// Each line and file is complete before the next starts; trajectory.tum and sweeps.jsonl are
// flushed per sweep so a run cut off reads back to its last sweep.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "armap/io/tum.hpp"
#include "armap/odometry/odometry_result.hpp"

namespace armap::odometry {

struct OutputOptions {
  bool write_scans = true;
  std::uint32_t scan_every = 1;  // keep every N-th sweep's scan (1 = all)
};

class OdometryOutputWriter {
 public:
  OdometryOutputWriter(const std::string& dir, const OutputOptions& options = {});
  ~OdometryOutputWriter();

  void write(const OdometryResult& result);
  void close();  // fsyncs both text files
  std::uint64_t sweeps() const { return sweeps_; }

 private:
  std::string dir_;
  OutputOptions options_;
  io::TumWriter tum_;
  std::FILE* jsonl_ = nullptr;
  std::uint64_t sweeps_ = 0;
};

// One sweeps.jsonl line (no newline), exposed for tests.
std::string sweep_json_line(std::uint64_t index, const OdometryResult& result);

}  // namespace armap::odometry
