#include "armap/io/pcap_reader.hpp"

#include <algorithm>
#include <array>

#include "armap/io/byte_order.hpp"
#include "armap/io/file_handle.hpp"
#include "armap/io/io_error.hpp"
#include "armap/io/pcap_format.hpp"
#include "buffered_reader.hpp"
#include "text_format.hpp"

namespace armap::io {

using detail::hex;

PcapReader::PcapReader(const std::string& path) : path_(path) {
  // 1 MiB: a lidar.pcap is read front to back at ~2 MB/s of recording, so big reads pay off.
  in_ = std::make_unique<detail::BufferedReader>(FileHandle(path, FileHandle::Mode::kRead), std::size_t{1} << 20);
  std::array<std::uint8_t, kPcapGlobalHeaderSize> g{};
  const std::size_t got = in_->read(g.data(), g.size());
  if (got == 0) throw IoError(path, "empty file: no pcap global header");
  if (got >= 4) {
    const std::uint32_t magic = load_le32(g.data());
    if (magic == kPcapMagicMicro || magic == kPcapMagicNano) {
      swapped_ = false;
    } else if (magic == kPcapMagicMicroSwapped || magic == kPcapMagicNanoSwapped) {
      swapped_ = true;
    } else if (magic == kPcapngMagic) {
      throw IoError(path,
                    "at byte 0: pcapng file (magic 0x0a0d0d0a); only classic pcap is supported "
                    "(convert with: editcap -F pcap in.pcapng out.pcap)");
    } else {
      throw IoError(path, "at byte 0: not a pcap file: magic " + hex(magic, 8) +
                              " (expected a1b2c3d4 or a1b23c4d in either byte order)");
    }
    nanosecond_ = magic == kPcapMagicNano || magic == kPcapMagicNanoSwapped;
  }
  if (got < g.size()) {
    throw IoError(path, "truncated global header: " + std::to_string(got) + " of 24 bytes");
  }
  const std::uint16_t major = swapped_ ? load_be16(g.data() + 4) : load_le16(g.data() + 4);
  if (major != 2) {
    throw IoError(path, "at byte 4: unsupported pcap version " + std::to_string(major) + " (expected 2)");
  }
  snaplen_ = field(g.data() + 16);
  // Bits 28..31 carry the optional FCS length, not the link type.
  linktype_ = field(g.data() + 20) & 0x0FFFFFFFU;
  // libpcap treats 0 and oversized snaplens as "the maximum"; so do we.
  max_caplen_ = (snaplen_ == 0 || snaplen_ > kPcapMaxSnaplen) ? kPcapMaxSnaplen : snaplen_;
  size_ = in_->file().size();
  zero_start_ = size_ - trailing_zero_bytes(in_->file(), kPcapGlobalHeaderSize, size_);
  in_->seek(kPcapGlobalHeaderSize);
}

PcapReader::~PcapReader() = default;
PcapReader::PcapReader(PcapReader&&) noexcept = default;
PcapReader& PcapReader::operator=(PcapReader&&) noexcept = default;

std::uint32_t PcapReader::field(const std::uint8_t* p) const { return swapped_ ? load_be32(p) : load_le32(p); }

bool PcapReader::rest_is_zero(std::uint64_t offset) {
  std::array<std::uint8_t, 4096> chunk{};
  bool zero = true;
  for (;;) {
    const std::size_t got = in_->read(chunk.data(), chunk.size());
    if (std::any_of(chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(got),
                    [](std::uint8_t b) { return b != 0; })) {
      zero = false;
      break;
    }
    if (got < chunk.size()) break;
  }
  if (!zero) in_->seek(offset + kPcapRecordHeaderSize);
  return zero;
}

bool PcapReader::end_with_tail(std::uint64_t offset, bool garbage) {
  done_ = true;
  tail_ = make_dropped_tail(in_->file(), offset, in_->file().size());
  tail_.garbage = garbage && tail_.zero_bytes < tail_.bytes;
  return false;
}

bool PcapReader::plausible_header(const std::uint8_t* h) const {
  const std::uint32_t sec = field(h);
  const std::uint32_t frac = field(h + 4);
  const std::uint32_t caplen = field(h + 8);
  const std::uint32_t orig_len = field(h + 12);
  // A day either side of the last record: a recording never jumps further, random bytes rarely land there.
  constexpr std::uint32_t kDay = 86400;
  const bool time_ok = records_ == 0 || (sec + kDay >= last_sec_ && sec <= last_sec_ + kDay);
  return caplen <= max_caplen_ && orig_len >= caplen && orig_len <= kPcapMaxSnaplen &&
         frac < (nanosecond_ ? 1'000'000'000U : 1'000'000U) && time_ok;
}

std::optional<std::uint64_t> PcapReader::find_resync(std::uint64_t offset) {
  FileHandle& file = in_->file();
  const std::uint64_t size = file.size();
  // A window big enough for a candidate header, its longest body and the next header.
  const std::uint64_t span = 2 * kPcapRecordHeaderSize + max_caplen_;
  std::vector<std::uint8_t> window;
  std::uint64_t window_start = 0;
  auto bytes_at = [&](std::uint64_t o, std::size_t n) -> const std::uint8_t* {
    if (o + n > size) return nullptr;
    if (o < window_start || o + n > window_start + window.size()) {
      window_start = o;
      window.resize(static_cast<std::size_t>(std::min<std::uint64_t>(size - o, span + (std::uint64_t{1} << 20))));
      file.seek(o);
      window.resize(file.read(window.data(), window.size()));
      if (n > window.size()) return nullptr;
    }
    return window.data() + (o - window_start);
  };
  for (std::uint64_t o = offset + 1; o + kPcapRecordHeaderSize <= size; ++o) {
    const std::uint8_t* h = bytes_at(o, kPcapRecordHeaderSize);
    if (h == nullptr) break;
    if (!plausible_header(h)) continue;
    const std::uint64_t next = o + kPcapRecordHeaderSize + field(h + 8);
    if (next == size) return o;
    const std::uint8_t* n = bytes_at(next, kPcapRecordHeaderSize);
    if (n != nullptr && plausible_header(n)) return o;
  }
  return std::nullopt;
}

bool PcapReader::next(PcapRecord& out) {
  if (done_) return false;
  const std::uint64_t at = in_->offset();
  std::array<std::uint8_t, kPcapRecordHeaderSize> h{};
  const std::size_t got = in_->read(h.data(), h.size());
  if (got < h.size()) return end_with_tail(at, false);
  // A power loss on a journalling file system can leave the file extended with zeros that were
  // never written. Such a tail parses as empty records stamped 1970; count it as the dropped tail.
  if (std::all_of(h.begin(), h.end(), [](std::uint8_t b) { return b == 0; }) && rest_is_zero(at)) {
    return end_with_tail(at, false);
  }
  const std::uint32_t sec = field(h.data());
  const std::uint32_t frac = field(h.data() + 4);
  const std::uint32_t caplen = field(h.data() + 8);
  const std::uint32_t orig_len = field(h.data() + 12);
  std::string bad;
  const std::uint32_t frac_limit = nanosecond_ ? 1'000'000'000U : 1'000'000U;
  if (caplen > kPcapMaxSnaplen) {
    bad = "caplen " + std::to_string(caplen) + " exceeds the 262144-byte maximum of any pcap (corrupt record header)";
  } else if (caplen > max_caplen_) {
    bad = "caplen " + std::to_string(caplen) + " exceeds snaplen " + std::to_string(max_caplen_);
  } else if (frac >= frac_limit) {
    bad = "timestamp fraction " + std::to_string(frac) + " out of range for a " +
          (nanosecond_ ? "nanosecond" : "microsecond") + " pcap (corrupt record header)";
  }
  if (!bad.empty()) {
    const std::optional<std::uint64_t> resume = find_resync(at);
    if (!resume) return end_with_tail(at, true);  // garbage from here to the end: the tail
    done_ = true;
    throw IoError(path(), "record " + std::to_string(records_ + 1) + " at byte " + std::to_string(at) + ": " + bad +
                              "; plausible records resume at byte " + std::to_string(*resume) +
                              ", so the file is corrupt in the middle, not cut off");
  }
  out.data.resize(caplen);
  const std::size_t body = in_->read(out.data.data(), caplen);
  const std::uint64_t end = at + kPcapRecordHeaderSize + caplen;
  // Cut short, or cut and padded by the zero fill (which then runs on past the record).
  if (body < caplen || (end > zero_start_ && end < size_)) {
    out.data.clear();
    return end_with_tail(at, false);
  }
  out.host_ns = static_cast<HostNs>(sec) * kNsPerSecond + static_cast<HostNs>(frac) * (nanosecond_ ? 1 : 1000);
  out.orig_len = orig_len;
  last_sec_ = sec;
  ++records_;
  return true;
}

}  // namespace armap::io
