// The reader rules of capture-bundle.md on a simulated bundle: with --rig a missing, unreadable
// or foreign manifest is a warning; capture statuses the reader does not know never stop it; a
// tool reads only the streams it needs. And what `check` must see: counters that repeat or go
// back (not 2^32 - 1 lost frames), camera files that are no images inside the bundle.
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "armap/config/shipped_files.hpp"
#include "armap/bundle/bundle_check.hpp"
#include "armap/bundle/bundle_reader.hpp"
#include "armap/bundle/captures_log.hpp"
#include "armap/io/byte_order.hpp"
#include "sim_bundle_fixture.hpp"

namespace armap::bundle {
namespace {

namespace fs = std::filesystem;
using test::copy_of_clean;

std::string rig_path() { return config::default_rig_path(); }

struct Counts {
  std::uint64_t lidar = 0, can = 0, imu = 0;
  std::vector<std::string> warnings;
  std::size_t captures = 0;
};

Counts read_all(const fs::path& dir, const BundleOpenOptions& options = {}) {
  BundleReader reader(dir.string(), options);
  BundleRecord r;
  Counts c;
  while (reader.next(r)) {
    c.lidar += r.kind == StreamKind::kLidar;
    c.can += r.kind == StreamKind::kCan;
    c.imu += r.kind == StreamKind::kImu;
  }
  c.warnings = reader.warnings();
  c.captures = reader.captures().size();
  return c;
}

bool contains(const std::vector<std::string>& texts, const std::string& needle) {
  return std::any_of(texts.begin(), texts.end(), [&](const std::string& t) { return t.find(needle) != t.npos; });
}

std::string all_of(const CheckReport& r) {
  std::string s;
  for (const auto& e : r.errors()) s += "error: " + e + "\n";
  for (const auto& w : r.warnings()) s += "warning: " + w + "\n";
  return s;
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::istringstream in(armap::test::read_text(file.string()));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

void write_lines(const fs::path& file, const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  armap::test::write_text(file.string(), text);
}

TEST(ReaderRules, ManifestProblemsAreWarningsWithRig) {
  const Counts clean = read_all(test::clean_bundle());
  ASSERT_GT(clean.lidar, 10000u);
  struct Variant {
    const char* name;
    void (*make)(const fs::path& manifest);
  };
  const Variant variants[] = {
      {"format_version \"2.1\"",
       [](const fs::path& m) {
         std::string t = armap::test::read_text(m.string());
         const auto at = t.find("\"format_version\": 1");
         ASSERT_NE(at, std::string::npos);
         t.replace(at, 19, "\"format_version\": \"2.1\"");
         armap::test::write_text(m.string(), t);
       }},
      {"missing", [](const fs::path& m) { fs::remove(m); }},
      {"a directory in its place",
       [](const fs::path& m) {
         fs::remove(m);
         fs::create_directory(m);
       }},
      {"mode 000", [](const fs::path& m) { fs::permissions(m, fs::perms::none); }},
      {"another writer's", [](const fs::path& m) {
         armap::test::write_text(m.string(), "{\"writer\": \"rosbag2\", \"storage\": \"mcap\", \"topics\": 3}\n");
       }}};
  for (const Variant& v : variants) {
    SCOPED_TRACE(v.name);
    const fs::path dir = copy_of_clean("manifest");
    v.make(dir / kManifest);
    const bool unreadable_for_us = std::string(v.name) != "mode 000" || ::geteuid() != 0;  // root reads mode 000

    BundleOpenOptions with_rig;
    with_rig.rig_path = rig_path();
    const Counts got = read_all(dir, with_rig);
    EXPECT_EQ(got.lidar, clean.lidar);
    EXPECT_EQ(got.can, clean.can);
    EXPECT_EQ(got.imu, clean.imu);
    if (unreadable_for_us) {
      EXPECT_TRUE(contains(got.warnings, "manifest.json")) << v.name;
    }

    if (unreadable_for_us) {
      try {
        read_all(dir);
        ADD_FAILURE() << "read without a rig";
      } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("--rig FILE"), std::string::npos) << e.what();
      }
    }
    CheckOptions co;
    co.rig_path = rig_path();
    const CheckReport report = check_bundle(dir.string(), co);
    EXPECT_TRUE(report.ok()) << all_of(report);
    if (unreadable_for_us) {
      EXPECT_TRUE(contains(report.warnings(), "manifest.json")) << all_of(report);
    }
    std::error_code ec;  // so that it can be removed again
    fs::permissions(dir / kManifest, fs::perms::owner_all, fs::perm_options::add, ec);
  }
}

TEST(ReaderRules, AnotherFormatVersionIsReadWithAWarning) {
  const fs::path dir = copy_of_clean("format2");
  Manifest m = read_manifest((dir / kManifest).string());
  m.format_version = 2;
  write_manifest((dir / kManifest).string(), m);
  const Counts got = read_all(dir);
  EXPECT_TRUE(contains(got.warnings, "format_version 2")) << (got.warnings.empty() ? "" : got.warnings[0]);
}

TEST(ReaderRules, UnknownAndNoImagesCaptureStatusesNeverStopAReader) {
  const fs::path dir = copy_of_clean("statuses");
  std::vector<std::string> lines = lines_of(dir / kCapturesJsonl);
  ASSERT_GE(lines.size(), 1u);
  EXPECT_NE(lines[0].find("\"status\":\"no_images\""), std::string::npos) << "the simulator renders no images";
  const auto at = lines[0].find("\"no_images\"");
  lines[0].replace(at, 11, "\"blurred\"");
  write_lines(dir / kCapturesJsonl, lines);
  test::refresh_manifest_sizes(dir);
  const Counts got = read_all(dir);
  EXPECT_EQ(got.captures, lines.size());
  EXPECT_TRUE(contains(got.warnings, "status \"blurred\" is none of ok, lens_failed, timeout, no_images"));
  const CheckReport report = check_bundle(dir.string());
  EXPECT_TRUE(report.ok()) << all_of(report);
  EXPECT_TRUE(contains(report.warnings(), "read as a capture without usable images")) << all_of(report);
}

TEST(ReaderRules, AToolReadsOnlyTheStreamsItNeeds) {
  const fs::path dir = copy_of_clean("streams");
  std::vector<std::string> can = lines_of(dir / kCanLog);
  can[50] = "this is no frame";
  write_lines(dir / kCanLog, can);
  fs::remove(dir / kImuXbus);
  armap::test::write_text((dir / kCapturesJsonl).string(), "{not json\n" + armap::test::read_text((dir / kCapturesJsonl).string()));
  BundleOpenOptions lidar_only;
  lidar_only.streams = kLidarStream;
  const Counts got = read_all(dir, lidar_only);
  EXPECT_EQ(got.lidar, read_all(test::clean_bundle()).lidar);
  EXPECT_EQ(got.can + got.imu, 0u);
  EXPECT_THROW(read_all(dir), std::runtime_error);  // all streams: imu.xbus is missing
}

TEST(ReaderRules, CaptureLogDamageIsAWarningForReaders) {
  const fs::path dir = copy_of_clean("capture_damage");
  std::vector<std::string> lines = lines_of(dir / kCapturesJsonl);
  lines.insert(lines.begin(), "{\"capture_id\": \"one\"}");
  write_lines(dir / kCapturesJsonl, lines);
  const Counts got = read_all(dir);
  EXPECT_EQ(got.captures, 0u);
  EXPECT_TRUE(contains(got.warnings, "captures.jsonl:1: capture_id"));
}

// lidar.pcap as raw records, to duplicate and reorder datagrams the way a network would.
struct PcapRecords {
  std::vector<std::uint8_t> header;
  std::vector<std::vector<std::uint8_t>> records;  // 16-byte header + frame
};

PcapRecords split_pcap(const fs::path& file) {
  const auto bytes = armap::test::read_file(file.string());
  PcapRecords p;
  p.header.assign(bytes.begin(), bytes.begin() + 24);
  for (std::size_t at = 24; at + 16 <= bytes.size();) {
    const std::size_t n = 16 + io::load_le32(bytes.data() + at + 8);
    p.records.emplace_back(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                           bytes.begin() + static_cast<std::ptrdiff_t>(at + n));
    at += n;
  }
  return p;
}

void join_pcap(const fs::path& file, const PcapRecords& p) {
  std::vector<std::uint8_t> bytes = p.header;
  for (const auto& r : p.records) bytes.insert(bytes.end(), r.begin(), r.end());
  armap::test::write_file(file.string(), bytes);
}

// Index of the n-th record whose UDP destination port is `port` (Ethernet 14 + IPv4 20 + 2).
std::size_t nth_record_to(const PcapRecords& p, std::uint16_t port, std::size_t n) {
  for (std::size_t i = 0; i < p.records.size(); ++i) {
    if (io::load_be16(p.records[i].data() + 16 + 36) == port && n-- == 0) return i;
  }
  ADD_FAILURE() << "no such record";
  return 0;
}

bool has_wrap_count(const std::string& text) {
  return text.find("4294967295") != std::string::npos || text.find("18446744073709551615") != std::string::npos ||
         text.find("65535 ") != std::string::npos;
}

TEST(ReaderRules, CheckSeesRepeatedAndBackwardCountersForWhatTheyAre) {
  {  // a TS_IMU_PULSE frame logged twice
    const fs::path dir = copy_of_clean("pulse_dup");
    std::vector<std::string> can = lines_of(dir / kCanLog);
    const auto it = std::find_if(can.begin() + 100, can.end(), [](const std::string& l) { return l.find(" 081#") != l.npos; });
    can.insert(it + 1, *it);
    write_lines(dir / kCanLog, can);
    const CheckReport r = check_bundle(dir.string(), {rig_path(), false});
    EXPECT_TRUE(contains(r.errors(), "repeats (the time server counts +1 per pulse)")) << all_of(r);
    EXPECT_FALSE(has_wrap_count(all_of(r))) << all_of(r);
  }
  {  // two pulse frames' sequence numbers exchanged: the second goes back
    const fs::path dir = copy_of_clean("pulse_back");
    std::vector<std::string> can = lines_of(dir / kCanLog);
    std::vector<std::size_t> pulses;
    for (std::size_t i = 100; i < can.size() && pulses.size() < 2; ++i) {
      if (can[i].find(" 081#") != std::string::npos) pulses.push_back(i);
    }
    ASSERT_EQ(pulses.size(), 2u);
    const std::size_t hash = can[pulses.front()].find('#');
    const std::string a = can[pulses.front()].substr(hash + 1, 8), b = can[pulses.back()].substr(hash + 1, 8);
    can[pulses.front()].replace(hash + 1, 8, b);
    can[pulses.back()].replace(hash + 1, 8, a);
    write_lines(dir / kCanLog, can);
    const CheckReport r = check_bundle(dir.string(), {rig_path(), false});
    EXPECT_TRUE(contains(r.errors(), "TS_IMU_PULSE sequence goes back by 1")) << all_of(r);
    EXPECT_FALSE(has_wrap_count(all_of(r))) << all_of(r);
  }
  {  // MSOP datagrams duplicated and reordered on the way (host times stay in order)
    const fs::path dir = copy_of_clean("msop_order");
    PcapRecords p = split_pcap(dir / kLidarPcap);
    const std::size_t a = nth_record_to(p, 6699, 300), b = nth_record_to(p, 6699, 301);
    std::swap_ranges(p.records[a].begin() + 16, p.records[a].end(), p.records[b].begin() + 16);
    const std::size_t c = nth_record_to(p, 6699, 500);
    std::vector<std::uint8_t> copy = p.records[c];
    std::copy(p.records[c + 1].begin(), p.records[c + 1].begin() + 16, copy.begin());  // the next one's time
    p.records.insert(p.records.begin() + static_cast<std::ptrdiff_t>(c) + 1, copy);
    join_pcap(dir / kLidarPcap, p);
    fs::remove(dir / kManifest);  // its byte and record counts no longer hold; not what is tested
    const CheckReport r = check_bundle(dir.string(), {rig_path(), false});
    EXPECT_TRUE(r.ok()) << all_of(r);
    EXPECT_TRUE(contains(r.warnings(), "lidar_h: 1 MSOP packets arrived out of order")) << all_of(r);
    EXPECT_TRUE(contains(r.warnings(), "lidar_h: 1 MSOP packets arrived twice")) << all_of(r);
    EXPECT_FALSE(contains(r.warnings(), "MSOP packets missing")) << all_of(r);
    EXPECT_FALSE(has_wrap_count(all_of(r))) << all_of(r);
  }
  {  // an MTData2 message recorded twice
    const fs::path dir = copy_of_clean("imu_dup");
    auto bytes = armap::test::read_file((dir / kImuXbus).string());
    std::size_t at = 0;
    for (int n = 0; n < 50; ++n) at = static_cast<std::size_t>(std::find(bytes.begin() + static_cast<std::ptrdiff_t>(at) + 1, bytes.end(), 0xFA) - bytes.begin());
    // Find a whole message at or after `at`: FA FF 36 LEN ... CS.
    while (!(bytes[at] == 0xFA && bytes[at + 1] == 0xFF && bytes[at + 2] == 0x36)) ++at;
    const std::size_t len = 4 + bytes[at + 3] + 1;
    bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at + len), bytes.begin() + static_cast<std::ptrdiff_t>(at),
                 bytes.begin() + static_cast<std::ptrdiff_t>(at + len));
    armap::test::write_file((dir / kImuXbus).string(), bytes);
    const CheckReport r = check_bundle(dir.string(), {rig_path(), false});
    EXPECT_TRUE(contains(r.errors(), "MTData2 PacketCounter values repeat")) << all_of(r);
    EXPECT_FALSE(has_wrap_count(all_of(r))) << all_of(r);
  }
}

TEST(ReaderRules, CaptureFilesMustBeImagesInsideTheBundle) {
  const fs::path dir = copy_of_clean("images");
  std::vector<std::string> lines = lines_of(dir / kCapturesJsonl);
  ASSERT_GE(lines.size(), 1u);
  const std::string id = lines[0].substr(lines[0].find(':') + 1, lines[0].find(',') - lines[0].find(':') - 1);
  const std::string d = "camera/" + id;
  fs::create_directories(dir / d);
  armap::test::write_file((dir / d / "lens0.jpg").string(), {0xFF, 0xD8, 0xFF, 0xE0, 0, 0x10, 'J', 'F', 'I', 'F'});
  armap::test::write_file((dir / d / "lens1.png").string(), {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n', 0});
  armap::test::write_text((dir / d / "lens2.jpg").string(), "not an image\n");
  armap::test::write_text((test::scratch().root() / "outside.jpg").string(), "\xFF\xD8\xFF");
  fs::remove(test::scratch().root() / "link.jpg");
  fs::create_symlink(test::scratch().root() / "outside.jpg", dir / d / "lens3.jpg");
  const std::string files = "[\"" + d + "/lens0.jpg\",\"" + d + "/lens1.png\",\"" + d + "/lens2.jpg\",\"" + d +
                            "/lens3.jpg\",\"../outside.jpg\",\"/etc/passwd\",\"" + d + "/lens9.jpg\"]";
  const auto f0 = lines[0].find("\"files\":[]");
  ASSERT_NE(f0, std::string::npos) << lines[0];
  lines[0].replace(f0, 10, "\"files\":" + files);
  lines[0].replace(lines[0].find("\"no_images\""), 11, "\"ok\"");
  write_lines(dir / kCapturesJsonl, lines);
  fs::remove(dir / kManifest);  // the capture log's size changed; not what is tested
  const CheckReport r = check_bundle(dir.string(), {rig_path(), false});
  const std::string who = "capture " + id + ": image ";
  EXPECT_FALSE(contains(r.errors(), who + d + "/lens0.jpg")) << all_of(r);
  EXPECT_FALSE(contains(r.errors(), who + d + "/lens1.png")) << all_of(r);
  EXPECT_TRUE(contains(r.errors(), who + d + "/lens2.jpg is neither a JPEG nor a PNG image")) << all_of(r);
  EXPECT_TRUE(contains(r.errors(), who + d + "/lens3.jpg is a symbolic link")) << all_of(r);
  EXPECT_TRUE(contains(r.errors(), who + "../outside.jpg leaves the bundle")) << all_of(r);
  EXPECT_TRUE(contains(r.errors(), who + "/etc/passwd is not a path relative to the bundle")) << all_of(r);
  EXPECT_TRUE(contains(r.errors(), who + d + "/lens9.jpg is missing")) << all_of(r);
}

}  // namespace
}  // namespace armap::bundle
