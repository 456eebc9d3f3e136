#include "armap/io/scan_spool.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "armap/io/byte_order.hpp"
#include "armap/io/io_error.hpp"

namespace armap::io {

namespace {
constexpr char kMagic[8] = {'A', 'R', 'M', 'S', 'P', 'O', 'O', 'L'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kRecordMagic = 0x50455753u;  // "SWEP" little endian
constexpr std::size_t kFileHeader = 12, kRecordHeader = 28, kPointBytes = 20;
constexpr std::size_t kFlushAt = std::size_t{1} << 20;

void put32(std::string& b, std::uint32_t v) {
  std::uint8_t x[4];
  store_le32(x, v);
  b.append(reinterpret_cast<const char*>(x), 4);
}
void put64(std::string& b, std::uint64_t v) {
  std::uint8_t x[8];
  store_le64(x, v);
  b.append(reinterpret_cast<const char*>(x), 8);
}
void putf(std::string& b, float v) { put32(b, std::bit_cast<std::uint32_t>(v)); }
}  // namespace

ScanSpoolWriter::ScanSpoolWriter(const std::string& path) : file_(path, FileHandle::Mode::kCreate) {
  buf_.append(kMagic, sizeof kMagic);
  put32(buf_, kVersion);
  buf_.reserve(kFlushAt + kRecordHeader + kPointBytes);
}

void ScanSpoolWriter::append(std::uint64_t index, const Scan& scan) {
  put32(buf_, kRecordMagic);
  put64(buf_, index);
  put64(buf_, static_cast<std::uint64_t>(scan.stamp_tst_us));
  put32(buf_, static_cast<std::uint32_t>(scan.points.size()));
  put32(buf_, scan.lidar_id);
  for (const LidarPoint& p : scan.points) {
    putf(buf_, p.x);
    putf(buf_, p.y);
    putf(buf_, p.z);
    put32(buf_, static_cast<std::uint32_t>(p.dt_ns));
    const float i = std::isfinite(p.intensity) ? std::clamp(p.intensity, 0.0f, 255.0f) : 0.0f;
    buf_.push_back(static_cast<char>(static_cast<std::uint8_t>(std::lround(i))));
    buf_.push_back(static_cast<char>(static_cast<std::uint8_t>(std::min<std::uint16_t>(p.ring, 255))));
    buf_.push_back(static_cast<char>(p.lidar_id));
    buf_.push_back(static_cast<char>(p.return_index));
    if (buf_.size() >= kFlushAt) {
      file_.write(buf_.data(), buf_.size());
      bytes_ += buf_.size();
      buf_.clear();
    }
  }
  ++sweeps_;
}

void ScanSpoolWriter::close() {
  file_.write(buf_.data(), buf_.size());
  bytes_ += buf_.size();
  buf_.clear();
  file_.close();
}

ScanSpoolReader::ScanSpoolReader(const std::string& path) : file_(path, FileHandle::Mode::kRead) {
  size_ = file_.size();
  std::uint8_t h[kFileHeader];
  if (file_.read(h, sizeof h) != sizeof h || std::memcmp(h, kMagic, sizeof kMagic) != 0) {
    throw IoError(path, "not a scan spool (no ARMSPOOL magic)");
  }
  if (load_le32(h + 8) != kVersion) {
    throw IoError(path, "scan spool version " + std::to_string(load_le32(h + 8)) + ", this build reads " +
                            std::to_string(kVersion));
  }
  offset_ = kFileHeader;
}

bool ScanSpoolReader::next(std::uint64_t& index, Scan& scan) {
  if (!damage_.empty() || offset_ == size_) return false;
  auto damaged = [&](const std::string& what) {
    damage_ = "sweep record at byte " + std::to_string(offset_) + ": " + what;
    return false;
  };
  if (size_ - offset_ < kRecordHeader) return damaged("file ends inside the record header");
  std::uint8_t h[kRecordHeader];
  if (file_.read(h, sizeof h) != sizeof h) return damaged("short read");
  if (load_le32(h) != kRecordMagic) return damaged("bad record magic");
  const std::uint64_t n = load_le32(h + 20);
  if (n * kPointBytes > size_ - offset_ - kRecordHeader) {
    return damaged(std::to_string(n) + " points claimed, " +
                   std::to_string((size_ - offset_ - kRecordHeader) / kPointBytes) + " present");
  }
  buf_.resize(n * kPointBytes);
  if (file_.read(buf_.data(), buf_.size()) != buf_.size()) return damaged("short read");
  index = load_le64(h + 4);
  scan.stamp_tst_us = static_cast<TstUs>(load_le64(h + 12));
  scan.lidar_id = static_cast<std::uint8_t>(load_le32(h + 24));
  scan.frame = ScanFrame::kBase;
  scan.complete = true;
  scan.points.resize(n);
  const auto* b = reinterpret_cast<const std::uint8_t*>(buf_.data());
  for (std::size_t i = 0; i < n; ++i, b += kPointBytes) {
    LidarPoint& p = scan.points[i];
    p.x = std::bit_cast<float>(load_le32(b));
    p.y = std::bit_cast<float>(load_le32(b + 4));
    p.z = std::bit_cast<float>(load_le32(b + 8));
    p.dt_ns = static_cast<std::int32_t>(load_le32(b + 12));
    p.intensity = b[16];
    p.ring = b[17];
    p.lidar_id = b[18];
    p.return_index = b[19];
  }
  offset_ += kRecordHeader + n * kPointBytes;
  return true;
}

}  // namespace armap::io
