#include <gtest/gtest.h>
#include <pcap/pcap.h>

#include <array>
#include <cstring>
#include <random>

#include "armap/io/byte_order.hpp"
#include "armap/io/io_error.hpp"
#include "armap/io/pcap_reader.hpp"
#include "armap/io/pcap_writer.hpp"
#include "armap/io/udp_frame.hpp"
#include "io_test_util.hpp"

namespace armap::io {
namespace {

using test::TempDir;

std::vector<std::uint8_t> frame_of(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> f(n);
  for (std::size_t i = 0; i < n; ++i) f[i] = static_cast<std::uint8_t>(seed + i * 7);
  return f;
}

// Hand-built pcap bytes so the reader is tested against the format, not against our writer.
struct PcapBytes {
  bool big_endian = false;
  std::vector<std::uint8_t> bytes;
  void u32(std::uint32_t v) {
    std::uint8_t b[4];
    big_endian ? store_be32(b, v) : store_le32(b, v);
    bytes.insert(bytes.end(), b, b + 4);
  }
  void u16(std::uint16_t v) {
    std::uint8_t b[2];
    big_endian ? store_be16(b, v) : store_le16(b, v);
    bytes.insert(bytes.end(), b, b + 2);
  }
  void header(std::uint32_t magic, std::uint32_t snaplen, std::uint32_t linktype) {
    u32(magic);
    u16(2);
    u16(4);
    u32(0);
    u32(0);
    u32(snaplen);
    u32(linktype);
  }
  void record(std::uint32_t sec, std::uint32_t frac, std::uint32_t caplen, std::uint32_t orig, std::size_t data_bytes) {
    u32(sec);
    u32(frac);
    u32(caplen);
    u32(orig);
    for (std::size_t i = 0; i < data_bytes; ++i) bytes.push_back(static_cast<std::uint8_t>(i));
  }
};

TEST(PcapWriter, GlobalHeaderIsNanosecondLittleEndianClassicPcap) {
  TempDir dir;
  const std::string path = dir.path("a.pcap");
  {
    PcapWriter w(path, kLinktypeEthernet, 65535);
    EXPECT_EQ(w.bytes(), 24U);
  }
  const std::vector<std::uint8_t> expected{0x4d, 0x3c, 0xb2, 0xa1, 2,    0,    4, 0, 0, 0, 0, 0,
                                           0,    0,    0,    0,    0xff, 0xff, 0, 0, 1, 0, 0, 0};
  EXPECT_EQ(test::read_file(path), expected);
}

TEST(PcapWriter, RecordLayoutAndCounters) {
  TempDir dir;
  const std::string path = dir.path("a.pcap");
  PcapWriter w(path);
  w.write(1'700'000'000'123'456'789, frame_of(5, 1));
  w.flush();
  EXPECT_EQ(w.records(), 1U);
  EXPECT_EQ(w.bytes(), 24U + 16U + 5U);
  const auto b = test::read_file(path);
  ASSERT_EQ(b.size(), w.bytes());
  EXPECT_EQ(load_le32(b.data() + 24), 1'700'000'000U);
  EXPECT_EQ(load_le32(b.data() + 28), 123'456'789U);
  EXPECT_EQ(load_le32(b.data() + 32), 5U);
  EXPECT_EQ(load_le32(b.data() + 36), 5U);
  EXPECT_EQ(b[40], 1);
}

TEST(PcapWriter, CutsFramesLongerThanSnaplenAndKeepsOrigLen) {
  TempDir dir;
  const std::string path = dir.path("a.pcap");
  {
    PcapWriter w(path, kLinktypeEthernet, 100);
    w.write(1, frame_of(150, 3));
    w.sync();
  }
  PcapReader r(path);
  PcapRecord rec;
  ASSERT_TRUE(r.next(rec));
  EXPECT_EQ(rec.data.size(), 100U);
  EXPECT_EQ(rec.orig_len, 150U);
  EXPECT_EQ(rec.data, frame_of(100, 3));
}

TEST(PcapWriter, RejectsWhatThePcapFormatCannotHold) {
  TempDir dir;
  EXPECT_THROW(PcapWriter(dir.path("a.pcap"), 1, 0), IoError);
  EXPECT_THROW(PcapWriter(dir.path("b.pcap"), 1, 300000), IoError);
  PcapWriter w(dir.path("c.pcap"));
  EXPECT_THROW(w.write(-1, frame_of(4, 0)), IoError);
  EXPECT_THROW(w.write((HostNs{1} << 32) * kNsPerSecond, frame_of(4, 0)), IoError);
  EXPECT_EQ(w.records(), 0U);
  EXPECT_THROW(PcapWriter(dir.path("missing-dir/d.pcap")), IoError);
}

TEST(PcapRoundTrip, RecordsComeBackUnchanged) {
  TempDir dir;
  const std::string path = dir.path("a.pcap");
  std::vector<std::pair<HostNs, std::vector<std::uint8_t>>> in;
  for (int i = 0; i < 50; ++i) {
    in.emplace_back(1'700'000'000'000'000'000 + i * 1'333'777,
                    frame_of(static_cast<std::size_t>(i * 31 % 1300), static_cast<std::uint8_t>(i)));
  }
  // An empty frame at the epoch is legal; it goes first because at the very end it would be
  // indistinguishable from a zero-filled tail (see AnAllZeroRecordFollowedByDataIsARecord).
  in.insert(in.begin(), {0, std::vector<std::uint8_t>{}});
  {
    PcapWriter w(path);
    for (const auto& [t, f] : in) w.write(t, f);
    EXPECT_EQ(w.records(), in.size());
  }
  PcapReader r(path);
  EXPECT_TRUE(r.nanosecond());
  EXPECT_FALSE(r.byte_swapped());
  EXPECT_EQ(r.linktype(), kLinktypeEthernet);
  PcapRecord rec;
  for (const auto& [t, f] : in) {
    ASSERT_TRUE(r.next(rec));
    EXPECT_EQ(rec.host_ns, t);
    EXPECT_EQ(rec.data, f);
    EXPECT_EQ(rec.orig_len, f.size());
  }
  EXPECT_FALSE(r.next(rec));
  EXPECT_FALSE(r.next(rec));
  EXPECT_EQ(r.records(), in.size());
  EXPECT_EQ(r.truncated_tail_bytes(), 0U);
}

// libpcap is the reference: whatever Wireshark and tcpdump see must be what we meant to write.
TEST(PcapRoundTrip, LibpcapReadsOurFilesAtNanosecondPrecision) {
  TempDir dir;
  const std::string path = dir.path("lidar.pcap");
  const UdpEndpoint src{{192, 168, 1, 200}, 6699};
  const UdpEndpoint dst{{192, 168, 1, 102}, 6699};
  std::vector<std::vector<std::uint8_t>> frames;
  std::vector<HostNs> times;
  {
    PcapWriter w(path);
    for (int i = 0; i < 20; ++i) {
      frames.push_back(
          build_udp_frame(src, dst, frame_of(1248, static_cast<std::uint8_t>(i)), static_cast<std::uint16_t>(i)));
      times.push_back(1'700'000'000'000'000'001 + i * 1'333'333);
      w.write(times.back(), frames.back());
    }
  }
  char err[PCAP_ERRBUF_SIZE] = {};
  pcap_t* p = pcap_open_offline_with_tstamp_precision(path.c_str(), PCAP_TSTAMP_PRECISION_NANO, err);
  ASSERT_NE(p, nullptr) << err;
  EXPECT_EQ(pcap_datalink(p), DLT_EN10MB);
  EXPECT_EQ(pcap_snapshot(p), 65535);
  pcap_pkthdr* h = nullptr;
  const u_char* data = nullptr;
  std::size_t n = 0;
  int rc = 0;
  while ((rc = pcap_next_ex(p, &h, &data)) == 1) {
    ASSERT_LT(n, frames.size());
    const HostNs ns = static_cast<HostNs>(h->ts.tv_sec) * kNsPerSecond + h->ts.tv_usec;  // tv_usec holds ns here
    EXPECT_EQ(ns, times[n]);
    EXPECT_EQ(h->caplen, frames[n].size());
    EXPECT_EQ(h->len, frames[n].size());
    EXPECT_EQ(std::memcmp(data, frames[n].data(), frames[n].size()), 0);
    ++n;
  }
  EXPECT_EQ(rc, PCAP_ERROR_BREAK);  // -2: clean end of file
  EXPECT_EQ(n, frames.size());
  pcap_close(p);
}

// The same comparison on real captures from other tools: micro- and nanosecond files.
void expect_same_as_libpcap(const std::string& path, std::size_t expected_records, bool nanosecond) {
  PcapReader ours(path);
  EXPECT_EQ(ours.nanosecond(), nanosecond);
  char err[PCAP_ERRBUF_SIZE] = {};
  pcap_t* p = pcap_open_offline_with_tstamp_precision(path.c_str(), PCAP_TSTAMP_PRECISION_NANO, err);
  ASSERT_NE(p, nullptr) << err;
  // libpcap maps the file's LINKTYPE_RAW (101) to its platform DLT_RAW (12); the rest are equal.
  EXPECT_EQ(pcap_datalink(p), ours.linktype() == kLinktypeRaw ? DLT_RAW : static_cast<int>(ours.linktype()));
  PcapRecord rec;
  pcap_pkthdr* h = nullptr;
  const u_char* data = nullptr;
  std::size_t n = 0;
  while (pcap_next_ex(p, &h, &data) == 1) {
    ASSERT_TRUE(ours.next(rec)) << "record " << n + 1;
    EXPECT_EQ(rec.host_ns, static_cast<HostNs>(h->ts.tv_sec) * kNsPerSecond + h->ts.tv_usec);
    ASSERT_EQ(rec.data.size(), h->caplen);
    EXPECT_EQ(rec.orig_len, h->len);
    EXPECT_EQ(std::memcmp(rec.data.data(), data, h->caplen), 0);
    ++n;
  }
  pcap_close(p);
  EXPECT_FALSE(ours.next(rec));
  EXPECT_EQ(n, expected_records);
  EXPECT_EQ(ours.records(), expected_records);
  EXPECT_EQ(ours.truncated_tail_bytes(), 0U);
}

TEST(PcapRealData, Rs16WashingHouseNanosecond) {
  ARMAP_REQUIRE_SHARED(path, "rs16-washing-house/rs16_washing_house.pcap");
  expect_same_as_libpcap(path, 3040, true);  // 3000 MSOP + 40 DIFOP (SOURCE.md)
}

TEST(PcapRealData, VeloviewVlp16Microsecond) {
  ARMAP_REQUIRE_SHARED(path, "vlp16-veloview/vlp-16-test-90deg-1-50-frames.pcap");
  expect_same_as_libpcap(path, 2269, false);  // 1902 data + 367 position packets (SOURCE.md)
}

TEST(PcapRealData, RustLidarUtilsMicrosecond) {
  ARMAP_REQUIRE_SHARED(a, "velodyne-rust-lidar-utils/velodyne_example.pcap");
  expect_same_as_libpcap(a, 84, false);
  ARMAP_REQUIRE_SHARED(b, "velodyne-rust-lidar-utils/velodyne_vlp16.pcap");
  expect_same_as_libpcap(b, 100, false);  // 84 data + 16 position packets
}

TEST(PcapReader, ReadsBigEndianMicrosecondFilesLikeLibpcap) {
  TempDir dir;
  const std::string path = dir.path("be.pcap");
  PcapBytes f;
  f.big_endian = true;
  f.header(kPcapMagicMicro, 65535, kLinktypeRaw);
  f.record(1'600'000'000, 999'999, 3, 60, 3);
  f.record(1'600'000'001, 0, 0, 0, 0);
  test::write_file(path, f.bytes);
  PcapReader r(path);
  EXPECT_TRUE(r.byte_swapped());
  EXPECT_FALSE(r.nanosecond());
  EXPECT_EQ(r.linktype(), kLinktypeRaw);
  PcapRecord rec;
  ASSERT_TRUE(r.next(rec));
  EXPECT_EQ(rec.host_ns, 1'600'000'000'999'999'000);
  EXPECT_EQ(rec.orig_len, 60U);
  EXPECT_EQ(rec.data, (std::vector<std::uint8_t>{0, 1, 2}));
  ASSERT_TRUE(r.next(rec));
  EXPECT_EQ(rec.host_ns, 1'600'000'001'000'000'000);
  EXPECT_FALSE(r.next(rec));
  expect_same_as_libpcap(path, 2, false);
}

TEST(PcapReader, ReadsBigEndianNanosecondFiles) {
  TempDir dir;
  const std::string path = dir.path("be-ns.pcap");
  PcapBytes f;
  f.big_endian = true;
  f.header(kPcapMagicNano, 65535, kLinktypeLinuxSll);
  f.record(10, 999'999'999, 2, 2, 2);
  test::write_file(path, f.bytes);
  PcapReader r(path);
  EXPECT_TRUE(r.byte_swapped());
  EXPECT_TRUE(r.nanosecond());
  EXPECT_EQ(r.linktype(), kLinktypeLinuxSll);
  PcapRecord rec;
  ASSERT_TRUE(r.next(rec));
  EXPECT_EQ(rec.host_ns, 10'999'999'999);
}

TEST(PcapReader, ReusesTheRecordBufferAfterWarmUp) {
  TempDir dir;
  const std::string path = dir.path("a.pcap");
  {
    PcapWriter w(path);
    w.write(0, frame_of(1500, 0));  // the largest first: later records fit its capacity
    for (int i = 0; i < 100; ++i) w.write(i, frame_of(static_cast<std::size_t>(1 + i * 13 % 1500), 1));
  }
  PcapReader r(path);
  PcapRecord rec;
  ASSERT_TRUE(r.next(rec));
  const std::uint8_t* buffer = rec.data.data();
  while (r.next(rec)) ASSERT_EQ(rec.data.data(), buffer) << "reallocated at record " << r.records();
  EXPECT_EQ(r.records(), 101U);
}

// --- hostile input ---------------------------------------------------------------------------

std::string error_of(const std::string& path) {
  return test::io_error_of(
      [](const std::string& p) {
        PcapReader r(p);
        PcapRecord rec;
        while (r.next(rec)) {
        }
      },
      path);
}

TEST(PcapHostile, EmptyFile) {
  TempDir dir;
  const std::string path = dir.path("lidar.pcap");
  test::write_file(path, {});
  EXPECT_EQ(error_of(path), path + ": empty file: no pcap global header");
}

TEST(PcapHostile, MissingFileNamesThePath) {
  TempDir dir;
  const std::string e = error_of(dir.path("nope.pcap"));
  EXPECT_NE(e.find("nope.pcap: cannot open for reading"), std::string::npos) << e;
}

TEST(PcapHostile, WrongMagic) {
  TempDir dir;
  const std::string path = dir.path("lidar.pcap");
  PcapBytes f;
  f.header(0x12345678, 65535, 1);
  test::write_file(path, f.bytes);
  EXPECT_EQ(
      error_of(path),
      path + ": at byte 0: not a pcap file: magic 0x12345678 (expected a1b2c3d4 or a1b23c4d in either byte order)");
}

TEST(PcapHostile, PcapngIsNamed) {
  TempDir dir;
  const std::string path = dir.path("lidar.pcap");
  PcapBytes f;
  f.header(kPcapngMagic, 65535, 1);
  test::write_file(path, f.bytes);
  EXPECT_NE(error_of(path).find("pcapng file"), std::string::npos);
}

TEST(PcapHostile, TruncatedGlobalHeaderAtEveryLength) {
  TempDir dir;
  const std::string path = dir.path("lidar.pcap");
  PcapBytes f;
  f.header(kPcapMagicNano, 65535, 1);
  for (std::size_t n = 1; n < 24; ++n) {
    test::write_file(path,
                     std::vector<std::uint8_t>(f.bytes.begin(), f.bytes.begin() + static_cast<std::ptrdiff_t>(n)));
    EXPECT_EQ(error_of(path), path + ": truncated global header: " + std::to_string(n) + " of 24 bytes");
  }
}

TEST(PcapHostile, UnsupportedVersion) {
  TempDir dir;
  const std::string path = dir.path("lidar.pcap");
  PcapBytes f;
  f.u32(kPcapMagicMicro);
  f.u16(3);
  f.u16(0);
  for (int i = 0; i < 4; ++i) f.u32(0);
  test::write_file(path, f.bytes);
  EXPECT_NE(error_of(path).find("unsupported pcap version 3"), std::string::npos);
}

// The tail contract: cut the file anywhere, and the reader returns exactly the complete records
// and counts exactly the rest.
TEST(PcapHostile, TruncatedTailIsReportedExactlyAtEveryCut) {
  TempDir dir;
  const std::string full = dir.path("full.pcap");
  std::vector<std::uint64_t> record_end;
  {
    PcapWriter w(full);
    for (int i = 0; i < 4; ++i) {
      w.write(1000 + i, frame_of(static_cast<std::size_t>(10 + 17 * i), 9));
      record_end.push_back(w.bytes());
    }
  }
  const auto bytes = test::read_file(full);
  const std::string cut = dir.path("cut.pcap");
  for (std::size_t n = 24; n <= bytes.size(); ++n) {
    test::write_file(cut, std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n)));
    PcapReader r(cut);
    PcapRecord rec;
    std::uint64_t complete = 0;
    while (r.next(rec)) ++complete;
    std::uint64_t end = 24;  // end of the last record that fits in the cut
    std::uint64_t expected_records = 0;
    for (std::uint64_t e : record_end) {
      if (e <= n) {
        end = e;
        ++expected_records;
      }
    }
    EXPECT_EQ(complete, expected_records) << "cut at " << n;
    EXPECT_EQ(r.records(), expected_records);
    EXPECT_EQ(r.truncated_tail_bytes(), n - end) << "cut at " << n;
  }
}

// An impossible record header with records after it is damage in the middle: an IoError naming
// the record, its byte and where plausible records resume.
TEST(PcapHostile, CaplenAboveSnaplenInTheMiddleNamesRecordByteAndResume) {
  TempDir dir;
  const std::string path = dir.path("lidar.pcap");
  PcapBytes f;
  f.header(kPcapMagicNano, 65535, 1);
  f.record(1, 0, 4, 4, 4);
  f.record(2, 0, 70000, 70000, 0);
  f.record(3, 0, 4, 4, 4);
  f.record(4, 0, 4, 4, 4);
  test::write_file(path, f.bytes);
  EXPECT_EQ(error_of(path), path +
                                ": record 2 at byte 44: caplen 70000 exceeds snaplen 65535; plausible records resume "
                                "at byte 60, so the file is corrupt in the middle, not cut off");
}

TEST(PcapHostile, CaplenAbove256KiBEvenWithUnlimitedSnaplen) {
  TempDir dir;
  const std::string path = dir.path("lidar.pcap");
  PcapBytes f;
  f.header(kPcapMagicNano, 0, 1);  // snaplen 0 = "unlimited" to libpcap
  f.record(1, 0, 262145, 262145, 0);
  f.record(1, 0, 4, 4, 4);
  f.record(1, 0, 4, 4, 4);
  test::write_file(path, f.bytes);
  EXPECT_EQ(error_of(path), path +
                                ": record 1 at byte 24: caplen 262145 exceeds the 262144-byte maximum of any pcap "
                                "(corrupt record header); plausible records resume at byte 40, so the file is corrupt "
                                "in the middle, not cut off");
  // 0xFFFFFFFF: what a desynchronised header typically shows; must not try to allocate 4 GiB.
  PcapBytes g;
  g.header(kPcapMagicMicro, 0xFFFFFFFF, 1);
  g.record(1, 0, 0xFFFFFFFF, 0xFFFFFFFF, 0);
  g.record(1, 0, 0, 0, 0);
  test::write_file(path, g.bytes);
  EXPECT_NE(error_of(path).find("caplen 4294967295 exceeds the 262144-byte maximum"), std::string::npos);
}

TEST(PcapHostile, TimestampFractionOutOfRange) {
  TempDir dir;
  const std::string path = dir.path("lidar.pcap");
  PcapBytes f;
  f.header(kPcapMagicMicro, 65535, 1);
  f.record(1, 1'000'000, 0, 0, 0);
  f.record(1, 0, 2, 2, 2);
  test::write_file(path, f.bytes);
  EXPECT_NE(error_of(path).find("record 1 at byte 24: timestamp fraction 1000000 out of range for a microsecond pcap"),
            std::string::npos);
  PcapBytes g;
  g.header(kPcapMagicNano, 65535, 1);
  g.record(1, 999'999'999, 0, 0, 0);  // the largest legal nanosecond fraction
  test::write_file(path, g.bytes);
  EXPECT_EQ(error_of(path), "");
}

// Two records of 100 bytes (times 5 and 6 ns) written by PcapWriter; the file's bytes.
std::vector<std::uint8_t> two_records(const std::string& path) {
  {
    PcapWriter w(path);
    w.write(5, frame_of(100, 1));
    w.write(6, frame_of(100, 2));
  }
  return test::read_file(path);
}

// Reads the whole file; returns how many records it gave (the reader keeps its tail()).
int read_to_end(PcapReader& r) {
  PcapRecord rec;
  int n = 0;
  while (r.next(rec)) ++n;
  return n;
}

// Bytes that are no record and no record after them: what a power loss can leave (stale blocks).
TEST(PcapHostile, GarbageToTheEndIsTheTail) {
  TempDir dir;
  const std::string path = dir.path("lidar.pcap");
  {
    PcapWriter w(path);
    w.write(1'700'000'000'000'000'000, frame_of(100, 1));
    w.write(1'700'000'000'001'000'000, frame_of(100, 2));
  }
  auto bytes = test::read_file(path);
  const std::size_t clean = bytes.size();
  std::mt19937_64 rng(7);
  const auto garbage = test::random_bytes(rng, 3000);
  bytes.insert(bytes.end(), garbage.begin(), garbage.end());
  test::write_file(path, bytes);
  PcapReader r(path);
  EXPECT_EQ(read_to_end(r), 2);
  EXPECT_EQ(r.tail().offset, clean);
  EXPECT_EQ(r.tail().bytes, 3000U);
  EXPECT_TRUE(r.tail().garbage);
  EXPECT_EQ(describe(r.tail(), "lidar.pcap", "record"),
            "lidar.pcap: 3,000 bytes after the last complete record dropped (garbage)");
}

TEST(PcapHostile, ZeroFilledTailAfterPowerLossIsTheTail) {
  TempDir dir;
  const std::string path = dir.path("lidar.pcap");
  auto bytes = two_records(path);
  bytes.resize(bytes.size() + 8192, 0);
  test::write_file(path, bytes);
  PcapReader r(path);
  EXPECT_EQ(read_to_end(r), 2);
  EXPECT_EQ(r.truncated_tail_bytes(), 8192U);
  EXPECT_EQ(r.tail().zero_bytes, 8192U);
  EXPECT_EQ(describe(r.tail(), "record"), "8,192 bytes after the last complete record dropped (zero-filled)");
}

// Cut inside a record and then extended with zeros: the record's own header is intact and the
// zeros complete its body, but it runs into the fill, so it is the tail, not a record.
TEST(PcapHostile, ARecordCutAndPaddedByTheZeroFillIsTheTail) {
  TempDir dir;
  const std::string path = dir.path("lidar.pcap");
  auto bytes = two_records(path);
  const std::size_t second = 24 + 16 + 100;
  bytes.resize(second + 16 + 40);  // 40 of the second record's 100 bytes made it
  bytes.resize(bytes.size() + 4096, 0);
  test::write_file(path, bytes);
  PcapReader r(path);
  EXPECT_EQ(read_to_end(r), 1);
  EXPECT_EQ(r.tail().offset, second);
  EXPECT_EQ(r.tail().bytes, 16U + 40U + 4096U);
  EXPECT_EQ(r.tail().zero_bytes, 4096U);
  EXPECT_FALSE(r.tail().garbage);
  EXPECT_EQ(describe(r.tail(), "record"),
            "4,152 bytes after the last complete record dropped (an incomplete record, then 4,096 zero bytes)");
}

// A last record that ends in zero bytes, with nothing after it, is a record.
TEST(PcapHostile, ZerosEndingTheLastRecordAreData) {
  TempDir dir;
  const std::string path = dir.path("lidar.pcap");
  std::vector<std::uint8_t> frame(50, 0);
  frame[0] = 1;
  {
    PcapWriter w(path);
    w.write(5, frame_of(10, 1));
    w.write(6, frame);
  }
  PcapReader r(path);
  EXPECT_EQ(read_to_end(r), 2);
  EXPECT_TRUE(r.tail().empty());
}

TEST(PcapHostile, AnAllZeroRecordFollowedByDataIsARecord) {
  TempDir dir;
  const std::string path = dir.path("lidar.pcap");
  {
    PcapWriter w(path);
    w.write(0, {});
    w.write(7, frame_of(3, 1));
  }
  PcapReader r(path);
  PcapRecord rec;
  ASSERT_TRUE(r.next(rec));
  EXPECT_EQ(rec.host_ns, 0);
  EXPECT_TRUE(rec.data.empty());
  ASSERT_TRUE(r.next(rec));
  EXPECT_EQ(rec.host_ns, 7);
  EXPECT_EQ(rec.data, frame_of(3, 1));
  EXPECT_FALSE(r.next(rec));
  EXPECT_EQ(r.truncated_tail_bytes(), 0U);
}

// Random bytes, half of them behind a valid global header so the record parser is reached: every
// outcome is a clean end or an IoError, and a clean end accounts for every byte of the file.
TEST(PcapHostile, RandomBuffersNeverCrash) {
  TempDir dir;
  const std::string path = dir.path("random.pcap");
  std::mt19937_64 rng(20240501);
  int clean = 0;
  int errors = 0;
  for (int i = 0; i < 2000; ++i) {
    std::vector<std::uint8_t> bytes;
    if (i % 2 == 0) {
      PcapBytes f;
      f.big_endian = (i % 4) == 0;
      f.header(i % 3 == 0 ? kPcapMagicMicro : kPcapMagicNano, static_cast<std::uint32_t>(rng() % 2000), 1);
      bytes = f.bytes;
      // Whole records with random content, then random tail bytes: the records must parse and
      // the tail must either be counted or (when it forms an impossible header) rejected.
      for (std::uint64_t k = rng() % 4; k > 0; --k) {
        const auto caplen = static_cast<std::uint32_t>(rng() % 64);
        f.bytes.clear();
        f.record(static_cast<std::uint32_t>(rng()), static_cast<std::uint32_t>(rng() % 1'000'000), caplen, 64, 0);
        const auto data = test::random_bytes(rng, caplen);
        bytes.insert(bytes.end(), f.bytes.begin(), f.bytes.end());
        bytes.insert(bytes.end(), data.begin(), data.end());
      }
      const auto noise = test::random_bytes(rng, rng() % 64);
      bytes.insert(bytes.end(), noise.begin(), noise.end());
    } else {
      bytes = test::random_bytes(rng, rng() % 600);
    }
    test::write_file(path, bytes);
    try {
      PcapReader r(path);
      PcapRecord rec;
      std::uint64_t used = 24;
      while (r.next(rec)) used += 16 + rec.data.size();
      EXPECT_EQ(used + r.truncated_tail_bytes(), bytes.size()) << "buffer " << i;
      ++clean;
    } catch (const IoError&) {
      ++errors;
    }
  }
  // Both paths must have been exercised, or the loop tested nothing.
  EXPECT_GT(clean, 100);
  EXPECT_GT(errors, 100);
}

}  // namespace
}  // namespace armap::io
