// A scratch file of de-skewed sweeps: the offline mapper writes every sweep while the odometry
// runs and reads them back once, when the optimised poses are known and the stable map fuses them.
// Memory then holds one sweep instead of the walk (a 3-minute walk is ~1800 sweeps of ~45k points:
// 1.6 GB as LidarPoints, 0.8 GB here, and 30 minutes ten times that).
//
// File: "ARMSPOOL" + u32 version, then per sweep a 28-byte header (u32 'SWEP', u64 index, i64
// stamp_tst_us, u32 points, u32 lidar id of the scan) and 20 bytes per point (f32 x y z, i32
// dt_ns, u8 intensity, u8 ring, u8 lidar_id, u8 return_index), little endian. Written by this
// process and read back by it, but read as hostile all the same: a record that claims more points
// than the file holds, or a bad magic, ends the reading at the last complete sweep, flagged.
#pragma once

#include <cstdint>
#include <string>

#include "armap/io/file_handle.hpp"
#include "armap/types/scan.hpp"

namespace armap::io {

class ScanSpoolWriter {
 public:
  // Creates (truncates) the file; IoError when it cannot.
  explicit ScanSpoolWriter(const std::string& path);
  // One sweep; intensity is stored rounded to 0..255 (the RS-16's reflectivity is a byte).
  void append(std::uint64_t index, const Scan& scan);
  // Flushes and closes; IoError on a deferred write error.
  void close();

  std::uint64_t sweeps() const { return sweeps_; }
  std::uint64_t bytes() const { return bytes_; }
  const std::string& path() const { return file_.path(); }

 private:
  FileHandle file_;
  std::string buf_;
  std::uint64_t sweeps_ = 0, bytes_ = 0;
};

class ScanSpoolReader {
 public:
  // IoError when the file cannot be opened or does not start with the spool's magic and version.
  explicit ScanSpoolReader(const std::string& path);
  // The next sweep into index and scan (frame kBase, complete, points as written). false at the end
  // of the file or at a damaged record (then damage() says what and where).
  bool next(std::uint64_t& index, Scan& scan);
  const std::string& damage() const { return damage_; }

 private:
  FileHandle file_;
  std::uint64_t offset_ = 0, size_ = 0;
  std::string damage_;
  std::string buf_;
};

}  // namespace armap::io
