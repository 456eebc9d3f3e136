#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "armap/io/candump_line.hpp"
#include "armap/io/candump_reader.hpp"
#include "armap/io/candump_writer.hpp"
#include "armap/io/io_error.hpp"
#include "io_test_util.hpp"

namespace armap::io {
namespace {

CanLogRecord frame(HostNs t, std::uint32_t id, std::vector<std::uint8_t> data, bool extended = false) {
  CanLogRecord r;
  r.host_ns = t;
  r.interface = "can0";
  r.can_id = id;
  r.extended = extended;
  r.dlc = static_cast<std::uint8_t>(data.size());
  std::copy(data.begin(), data.end(), r.data.begin());
  return r;
}

bool same(const CanLogRecord& a, const CanLogRecord& b) {
  return a.host_ns == b.host_ns && a.interface == b.interface && a.can_id == b.can_id && a.extended == b.extended &&
         a.rtr == b.rtr && a.dlc == b.dlc && a.data == b.data && a.error_frame == b.error_frame;
}

TEST(CandumpLine, FormatsExactlyAsCandumpL) {
  EXPECT_EQ(
      format_candump_line(frame(1'700'000'000'123'456'000, 0x080, {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77})),
      "(1700000000.123456) can0 080#0011223344556677");
  EXPECT_EQ(format_candump_line(frame(1'700'000'000'000'001'000, 0x090, {0xab, 0x0c})),
            "(1700000000.000001) can0 090#AB0C");
  EXPECT_EQ(format_candump_line(frame(0, 0x7FF, {})), "(0000000000.000000) can0 7FF#");
  EXPECT_EQ(format_candump_line(frame(5'000, 0x12345678, {0xde, 0xad, 0xbe, 0xef}, true)),
            "(0000000000.000005) can0 12345678#DEADBEEF");
  EXPECT_EQ(format_candump_line(frame(1'000, 0x001, {}, true)), "(0000000000.000001) can0 00000001#");
}

TEST(CandumpLine, SubMicrosecondDigitsAreDroppedNotRounded) {
  // Flooring keeps the order of frames that were 1 us apart; rounding could swap two of them.
  EXPECT_EQ(format_candump_line(frame(1'700'000'000'123'456'999, 0x081, {})), "(1700000000.123456) can0 081#");
}

TEST(CandumpLine, RemoteAndErrorFrames) {
  CanLogRecord r = frame(1'000'000, 0x123, {});
  r.rtr = true;
  EXPECT_EQ(format_candump_line(r), "(0000000000.001000) can0 123#R");
  r.dlc = 8;
  EXPECT_EQ(format_candump_line(r), "(0000000000.001000) can0 123#R8");
  CanLogRecord e = frame(0, 0x004, {0, 0, 0x08, 0, 0, 0, 0, 0});
  e.error_frame = true;
  EXPECT_EQ(format_candump_line(e), "(0000000000.000000) can0 20000004#0000080000000000");

  CanLogRecord p;
  ASSERT_TRUE(parse_candump_line("(1700000000.500000) can0 123#R", p, nullptr));
  EXPECT_TRUE(p.rtr);
  EXPECT_EQ(p.dlc, 0);
  ASSERT_TRUE(parse_candump_line("(1700000000.500000) can0 1ABCDEF0#r5", p, nullptr));
  EXPECT_TRUE(p.rtr);
  EXPECT_TRUE(p.extended);
  EXPECT_EQ(p.can_id, 0x1ABCDEF0U);
  EXPECT_EQ(p.dlc, 5);
  ASSERT_TRUE(parse_candump_line("(1700000000.500000) can0 20000004#0000080000000000", p, nullptr));
  EXPECT_TRUE(p.error_frame);
  EXPECT_FALSE(p.extended);
  EXPECT_EQ(p.can_id, 0x4U);
  EXPECT_EQ(p.data[2], 0x08);
}

TEST(CandumpLine, ParsesWhatOtherWritersProduce) {
  CanLogRecord p;
  std::string why;
  ASSERT_TRUE(parse_candump_line("(1700000000.123456) can0 080#0011223344556677", p, &why)) << why;
  EXPECT_EQ(p.host_ns, 1'700'000'000'123'456'000);
  EXPECT_EQ(p.interface, "can0");
  EXPECT_EQ(p.can_id, 0x080U);
  EXPECT_FALSE(p.extended);
  EXPECT_EQ(p.dlc, 8);
  EXPECT_EQ(p.data[7], 0x77);
  // lowercase hex, CRLF, '.' separators (cansend syntax), direction suffix, other fraction widths
  ASSERT_TRUE(parse_candump_line("(1.5) vcan12 0ab#de.ad.be\r", p, &why)) << why;
  EXPECT_EQ(p.host_ns, 1'500'000'000);
  EXPECT_EQ(p.interface, "vcan12");
  EXPECT_EQ(p.can_id, 0x0ABU);
  EXPECT_EQ(p.dlc, 3);
  EXPECT_EQ(p.data[2], 0xBE);
  EXPECT_EQ(p.data[3], 0x00);
  ASSERT_TRUE(parse_candump_line("(1700000000.123456789) can0 080# R", p, &why)) << why;
  EXPECT_EQ(p.host_ns, 1'700'000'000'123'456'789);
  EXPECT_EQ(p.dlc, 0);
  ASSERT_TRUE(parse_candump_line("(1700000000.000001)  can0   7FF#01 T", p, &why)) << why;
  EXPECT_EQ(p.can_id, 0x7FFU);
}

TEST(CandumpLine, MalformedLinesSayWhy) {
  const std::string t = "(1700000000.123456) can0 ";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"", "empty line"},
      {"1700000000.123456) can0 080#00", "expected '(' and a timestamp"},
      {"(abc.123456) can0 080#00", "expected digits after '('"},
      {"(1700000000123456) can0 080#00", "seconds have more than 10 digits"},
      {"(9999999999.000000) can0 080#00", "do not fit int64 nanoseconds"},  // fuzz finding: overflowed
      {"(1700000000,123456) can0 080#00", "expected '.' after the seconds"},
      {"(1700000000.) can0 080#00", "expected digits after '.'"},
      {"(1700000000.123456 can0 080#00", "expected ')'"},
      {"(17000000000.123456) can0 080#00", "more than 10 digits"},
      {"(1.1234567890) can0 080#00", "more than 9 digits"},
      {"(1700000000.123456)can0 080#00", "expected a blank after the timestamp"},
      {"(1700000000.123456)", "expected a blank after the timestamp"},
      {"(1700000000.123456) 080#00", "missing interface name before the frame"},
      {t, "missing frame after the interface name"},
      {"(1700000000.123456) can0", "missing frame after the interface name"},
      {"(1700000000.123456) averyveryverylongname 080#00", "interface name longer than 15 characters"},
      {t + "0800011", "no '#'"},
      {t + "0800#00", "3 (standard) or 8 (extended) hex digits, found 4"},
      {t + "#00", "found 0"},
      {t + "08G#00", "bad hex digit 'G' in CAN id"},
      {t + "800#00", "standard CAN id above 0x7FF"},
      {t + "40000000#00", "extended CAN id above 0x1FFFFFFF"},
      {t + "60000000#00", "CAN id above 0x3FFFFFFF"},
      {t + "080#001", "odd number of hex digits"},
      {t + "080#0.01", "odd number of hex digits"},
      {t + "080#001122334455667788", "more than 8 data bytes"},
      {t + "080#0G", "bad hex digit 'G' in the data"},
      {t + "080##10011", "CAN FD frame ('##') not supported"},
      {t + "123#R9", "DLC after 'R' must be a digit 0..8"},
      {t + "123#R12", "at most one DLC digit"},
      {t + "20000004#R", "error frame with the RTR flag"},
      {t + "080#1122_9", "len8_dlc"},
      {t + "080#00 extra", "unexpected text after the frame"},
      {"(1700000000.123456) ca\x01n0 080#00", "control character in the interface name"},
  };
  for (const auto& [line, reason] : cases) {
    CanLogRecord out = frame(42, 0x1, {9});
    const CanLogRecord before = out;
    std::string why;
    EXPECT_FALSE(parse_candump_line(line, out, &why)) << line;
    EXPECT_NE(why.find(reason), std::string::npos) << "line: " << line << "\nwhy: " << why << "\nwanted: " << reason;
    EXPECT_TRUE(same(out, before)) << "output modified for: " << line;
  }
}

TEST(CandumpLine, FormatRefusesRecordsCandumpCouldNotWrite) {
  auto bad = [](auto change) {
    CanLogRecord r = frame(1, 0x80, {1});
    change(r);
    return r;
  };
  EXPECT_THROW(format_candump_line(bad([](CanLogRecord& r) { r.host_ns = -1; })), std::invalid_argument);
  EXPECT_THROW(format_candump_line(bad([](CanLogRecord& r) { r.can_id = 0x800; })), std::invalid_argument);
  EXPECT_THROW(format_candump_line(bad([](CanLogRecord& r) {
                 r.extended = true;
                 r.can_id = 0x20000000;
               })),
               std::invalid_argument);
  EXPECT_THROW(format_candump_line(bad([](CanLogRecord& r) { r.dlc = 9; })), std::invalid_argument);
  EXPECT_THROW(format_candump_line(bad([](CanLogRecord& r) { r.interface.clear(); })), std::invalid_argument);
  EXPECT_THROW(format_candump_line(bad([](CanLogRecord& r) { r.interface = "can 0"; })), std::invalid_argument);
  EXPECT_THROW(format_candump_line(bad([](CanLogRecord& r) { r.interface = "sixteen_chars_xx"; })),
               std::invalid_argument);
}

std::vector<CanLogRecord> random_records(std::mt19937_64& rng, std::size_t n) {
  std::vector<CanLogRecord> v;
  HostNs t = 1'700'000'000'000'000'000;
  for (std::size_t i = 0; i < n; ++i) {
    t += static_cast<HostNs>(rng() % 20'000'000) * 1000;  // whole microseconds survive exactly
    CanLogRecord r;
    r.host_ns = t;
    r.interface = i % 5 == 0 ? "vcan1" : "can0";
    r.extended = rng() % 4 == 0;
    r.can_id = static_cast<std::uint32_t>(rng() & (r.extended ? 0x1FFFFFFFU : 0x7FFU));
    r.rtr = rng() % 10 == 0;
    r.dlc = static_cast<std::uint8_t>(rng() % 9);
    if (!r.rtr) {
      for (std::size_t k = 0; k < r.dlc; ++k) r.data[k] = static_cast<std::uint8_t>(rng());
    }
    v.push_back(r);
  }
  return v;
}

TEST(CandumpLine, ParseInvertsFormat) {
  std::mt19937_64 rng(3);
  for (const CanLogRecord& r : random_records(rng, 5000)) {
    CanLogRecord back;
    std::string why;
    const std::string line = format_candump_line(r);
    ASSERT_TRUE(parse_candump_line(line, back, &why)) << line << ": " << why;
    ASSERT_TRUE(same(r, back)) << line;
  }
}

TEST(CandumpFile, WriterAndReaderRoundTrip) {
  test::TempDir dir;
  const std::string path = dir.path("can.log");
  std::mt19937_64 rng(11);
  const auto records = random_records(rng, 2000);
  {
    CandumpWriter w(path);
    for (const auto& r : records) w.write(r);
    w.sync();
    EXPECT_EQ(w.records(), records.size());
    EXPECT_EQ(w.bytes(), test::read_file(path).size());
  }
  CandumpReader r(path);
  CanLogRecord rec;
  std::size_t i = 0;
  while (r.next(rec)) {
    ASSERT_LT(i, records.size());
    ASSERT_TRUE(same(rec, records[i])) << "line " << i + 1;
    ++i;
  }
  EXPECT_EQ(i, records.size());
  EXPECT_EQ(r.records(), records.size());
  EXPECT_EQ(r.truncated_tail_bytes(), 0U);
}

TEST(CandumpFile, EmptyFileHasNoRecords) {
  test::TempDir dir;
  const std::string path = dir.path("can.log");
  test::write_text(path, "");
  CandumpReader r(path);
  CanLogRecord rec;
  EXPECT_FALSE(r.next(rec));
  EXPECT_EQ(r.records(), 0U);
  EXPECT_EQ(r.truncated_tail_bytes(), 0U);
}

TEST(CandumpFile, TruncatedTailIsReportedExactlyAtEveryCut) {
  test::TempDir dir;
  const std::string text =
      "(1700000000.000001) can0 080#0011223344556677\n"
      "(1700000000.010000) can0 081#0100000010270000\n"
      "(1700000000.020000) can0 090#0103\n";
  const std::string path = dir.path("can.log");
  for (std::size_t n = 0; n <= text.size(); ++n) {
    test::write_text(path, text.substr(0, n));
    CandumpReader r(path);
    CanLogRecord rec;
    std::uint64_t got = 0;
    while (r.next(rec)) ++got;
    const std::size_t last_nl = n == 0 ? std::string::npos : text.rfind('\n', n - 1);
    const std::size_t complete_end = last_nl == std::string::npos ? 0 : last_nl + 1;
    const auto expected =
        static_cast<std::uint64_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(n), '\n'));
    EXPECT_EQ(got, expected) << "cut at " << n;
    EXPECT_EQ(r.truncated_tail_bytes(), n - complete_end) << "cut at " << n;
  }
}

TEST(CandumpFile, MalformedLineInTheMiddleNamesFileAndLine) {
  test::TempDir dir;
  const std::string path = dir.path("can.log");
  test::write_text(path,
                   "(1700000000.000001) can0 080#00\n"
                   "(1700000000.000002) can0 0G0#00\n"
                   "(1700000000.000003) can0 080#00\n");
  CandumpReader r(path);
  CanLogRecord rec;
  ASSERT_TRUE(r.next(rec));
  try {
    r.next(rec);
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), path +
                                         ":2: bad hex digit 'G' in CAN id (line 3 is a valid frame again, so this "
                                         "is damage in the middle, not a cut-off tail)");
  }
  EXPECT_FALSE(r.next(rec));  // stays at its end
}

TEST(CandumpFile, BinaryGarbageWithFramesAfterItIsAClearError) {
  test::TempDir dir;
  const std::string path = dir.path("can.log");
  std::string text(5000, 'A');
  text += "\n(1700000000.000001) can0 080#00\n";
  test::write_text(path, text);
  CandumpReader r(path);
  CanLogRecord rec;
  try {
    r.next(rec);
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), path +
                                         ":1: line longer than 1024 bytes (not a candump log?) (line 2 is a valid "
                                         "frame again, so this is damage in the middle, not a cut-off tail)");
  }
}

// What a power loss leaves: the file's new size committed, its blocks never written (zeros), or
// stale blocks (garbage). Either is the tail: dropped, measured, described.
TEST(CandumpFile, ZeroAndGarbageTailsAreDroppedAndDescribed) {
  test::TempDir dir;
  const std::string path = dir.path("can.log");
  const std::string lines =
      "(1700000000.000001) can0 080#0011223344556677\n"
      "(1700000000.010000) can0 081#0100000010270000\n";
  const std::string cut = "(1700000000.020000) can0 09";
  struct Case {
    std::string tail;
    std::string description;
  };
  std::mt19937_64 rng(11);
  const auto noise = test::random_bytes(rng, 2000);
  const std::vector<Case> cases = {
      {std::string(1024, '\0'), "1,024 bytes after the last complete line dropped (zero-filled)"},
      {std::string(65536, '\0'), "65,536 bytes after the last complete line dropped (zero-filled)"},
      {cut + std::string(4096, '\0'),
       "4,123 bytes after the last complete line dropped (an incomplete line, then 4,096 zero bytes)"},
      {cut, "27 bytes after the last complete line dropped (an incomplete line)"},
      {std::string(noise.begin(), noise.end()), "2,000 bytes after the last complete line dropped (garbage)"},
      {"not a frame\n", "12 bytes after the last complete line dropped (garbage)"},
  };
  for (const Case& c : cases) {
    test::write_text(path, lines + c.tail);
    CandumpReader r(path);
    CanLogRecord rec;
    std::uint64_t n = 0;
    while (r.next(rec)) ++n;
    EXPECT_EQ(n, 2U) << c.description;
    EXPECT_EQ(r.tail().offset, lines.size()) << c.description;
    EXPECT_EQ(r.tail().bytes, c.tail.size()) << c.description;
    EXPECT_EQ(describe(r.tail(), "line"), c.description);
  }
}

TEST(CandumpFile, NoAllocationPerLineAfterWarmUp) {
  test::TempDir dir;
  const std::string path = dir.path("can.log");
  std::mt19937_64 rng(5);
  {
    CandumpWriter w(path);
    for (const auto& r : random_records(rng, 300)) w.write(r);
  }
  CandumpReader r(path);
  CanLogRecord rec;
  ASSERT_TRUE(r.next(rec));
  const char* name = rec.interface.data();
  while (r.next(rec)) ASSERT_EQ(rec.interface.data(), name);
}

TEST(CandumpFile, RandomInputNeverCrashes) {
  test::TempDir dir;
  const std::string path = dir.path("can.log");
  std::mt19937_64 rng(99);
  const std::string good = "(1700000000.000001) can0 080#0011223344556677\n";
  int clean = 0, errors = 0;
  for (int i = 0; i < 2000; ++i) {
    std::string text;
    if (i % 2 == 0) {
      const auto b = test::random_bytes(rng, rng() % 300);
      text.assign(b.begin(), b.end());
    } else {
      for (int k = 0; k < 4; ++k) text += good;
      for (int k = 0; k < 2; ++k) text[rng() % text.size()] = static_cast<char>(rng());
      text.resize(rng() % (text.size() + 1));
    }
    test::write_text(path, text);
    try {
      CandumpReader r(path);
      CanLogRecord rec;
      while (r.next(rec)) {
      }
      ++clean;
    } catch (const IoError&) {
      ++errors;
    }
  }
  EXPECT_GT(clean, 100);
  EXPECT_GT(errors, 100);
}

// can-utils is the reference: log2asc must accept our log and see the same frames.
TEST(CandumpFile, Log2ascAcceptsOurLogs) {
  if (!test::have_program("log2asc")) GTEST_SKIP() << "log2asc not installed (apt-get install -y can-utils)";
  test::TempDir dir;
  const std::string path = dir.path("can.log");
  std::mt19937_64 rng(17);
  auto records = random_records(rng, 200);
  for (auto& r : records) r.interface = "can0";
  {
    CandumpWriter w(path);
    for (const auto& r : records) w.write(r);
  }
  std::string out;
  ASSERT_EQ(test::run_command("log2asc -I '" + path + "' can0 2>&1", out), 0) << out;
  // log2asc: 3 header lines, then "<rel time> <channel> <id>[x] Rx <d|r> <dlc> <bytes...>".
  std::istringstream lines(out);
  std::string line;
  for (int k = 0; k < 3; ++k) std::getline(lines, line);
  std::size_t n = 0;
  while (std::getline(lines, line)) {
    ASSERT_LT(n, records.size()) << line;
    const CanLogRecord& r = records[n];
    std::istringstream f(line);
    std::string time, channel, id, dir_text, kind;
    unsigned dlc = 0;
    f >> time >> channel >> id >> dir_text >> kind >> dlc;
    char expected_id[16];
    std::snprintf(expected_id, sizeof expected_id, r.extended ? "%Xx" : "%X", r.can_id);
    EXPECT_EQ(id, expected_id) << line;
    EXPECT_EQ(channel, "1");
    EXPECT_EQ(kind, r.rtr ? "r" : "d") << line;
    EXPECT_EQ(dlc, r.dlc) << line;
    const HostNs rel_us = (r.host_ns - records[0].host_ns) / 1000;
    char expected_time[32];
    std::snprintf(expected_time, sizeof expected_time, "%lld.%06lld", static_cast<long long>(rel_us / 1'000'000),
                  static_cast<long long>(rel_us % 1'000'000));
    EXPECT_EQ(time, expected_time) << line;
    if (!r.rtr) {
      for (unsigned k = 0; k < r.dlc; ++k) {
        std::string byte;
        f >> byte;
        EXPECT_EQ(std::stoul(byte, nullptr, 16), r.data[k]) << line;
      }
    }
    ++n;
  }
  EXPECT_EQ(n, records.size());
}

}  // namespace
}  // namespace armap::io
