// Power-loss tails on a simulated bundle: every stream ends in what a power cut leaves (the zeros
// of a journalling file system, 1 KiB and 64 KiB; garbage; a record cut at a random offset, with
// and without a zero fill after it). Readers read to the last complete record and say how much
// they dropped; `recover` closes such a bundle and says the same; `check` warns about the tails
// of a recovered bundle and calls them errors in one that claims it was closed cleanly.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "armap/bundle/bundle_check.hpp"
#include "armap/bundle/bundle_reader.hpp"
#include "armap/bundle/bundle_recovery.hpp"
#include "armap/io/byte_order.hpp"
#include "armap/io/xbus_file_reader.hpp"
#include "sim_bundle_fixture.hpp"

namespace armap::bundle {
namespace {

namespace fs = std::filesystem;
using test::append_bytes;
using test::copy_of_clean;
using test::mark_recording;

// Where each record of a clean stream file ends (offsets one past its last byte), in order.
std::vector<std::uint64_t> record_ends(const std::string& file) {
  const fs::path path = fs::path(test::clean_bundle()) / file;
  const std::vector<std::uint8_t> bytes = armap::test::read_file(path.string());
  std::vector<std::uint64_t> ends;
  if (file == kLidarPcap) {
    for (std::uint64_t at = 24; at + 16 <= bytes.size();) {
      at += 16 + io::load_le32(bytes.data() + at + 8);
      ends.push_back(at);
    }
  } else if (file == kImuXbus) {
    io::XbusFileReader reader(path.string());
    io::XbusMessage m;
    while (reader.next(m)) ends.push_back(m.stream_offset + (m.payload.size() >= 255 ? 6 : 4) + m.payload.size() + 1);
  } else {
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      if (bytes[i] == '\n') ends.push_back(i + 1);
    }
  }
  return ends;
}

struct ReadBack {
  std::map<std::string, StreamTail> tails;
  std::vector<std::string> dropped;
};

ReadBack read_all(const fs::path& dir) {
  BundleReader reader(dir.string());
  BundleRecord r;
  while (reader.next(r)) {
  }
  ReadBack out;
  for (const StreamTail& t : reader.tails()) out.tails[t.file] = t;
  out.dropped = reader.dropped_tails();
  return out;
}

const char* record_name(const std::string& file) {
  if (file == kLidarPcap) return "record";
  if (file == kImuXbus) return "message";
  return "line";
}

bool contains(const std::vector<std::string>& texts, const std::string& needle) {
  return std::any_of(texts.begin(), texts.end(), [&](const std::string& t) { return t.find(needle) != t.npos; });
}

const std::vector<std::string> kStreams = {kLidarPcap, kCanLog, kImuXbus, kCapturesJsonl};

TEST(PowerLossTails, CleanBundleDropsNothing) {
  ASSERT_TRUE(fs::exists(fs::path(test::clean_bundle()) / kCapturesJsonl));
  const ReadBack clean = read_all(test::clean_bundle());
  for (const std::string& f : kStreams) {
    EXPECT_TRUE(clean.tails.at(f).tail.empty()) << f;
    EXPECT_EQ(clean.tails.at(f).records, record_ends(f).size()) << f;
  }
  EXPECT_GE(clean.tails.at(kCapturesJsonl).records, 1u) << "the test bundle should hold a capture";
}

// Zeros appended to one stream of a bundle that was being recorded: read, recovered, checked.
TEST(PowerLossTails, ZeroFillOfOneAndSixtyFourKiBOnEveryStream) {
  for (const std::string& file : kStreams) {
    for (const std::size_t zeros : {std::size_t{1024}, std::size_t{65536}}) {
      SCOPED_TRACE(file + " + " + std::to_string(zeros) + " zero bytes");
      const fs::path dir = copy_of_clean("zeros");
      mark_recording(dir);
      append_bytes(dir / file, std::vector<std::uint8_t>(zeros, 0));
      const std::string expected = file + ": " + io::with_thousands(zeros) + " bytes after the last complete " +
                                   record_name(file) + " dropped (zero-filled)";

      const ReadBack got = read_all(dir);
      for (const std::string& f : kStreams) EXPECT_EQ(got.tails.at(f).records, record_ends(f).size()) << f;
      EXPECT_EQ(got.tails.at(file).tail.bytes, zeros);
      EXPECT_EQ(got.dropped, std::vector<std::string>{expected});

      const RecoveryResult rec = recover_bundle(dir.string());
      EXPECT_EQ(rec.manifest.closing_state, ClosingState::kRecovered);
      const auto it = std::find_if(rec.tails.begin(), rec.tails.end(), [&](const StreamTail& t) { return t.file == file; });
      ASSERT_NE(it, rec.tails.end());
      EXPECT_EQ(it->describe(), expected);
      EXPECT_EQ(rec.manifest.files.at(file).bytes, fs::file_size(dir / file));

      const CheckReport report = check_bundle(dir.string());
      EXPECT_TRUE(report.ok()) << (report.errors().empty() ? "" : report.errors().front());
      EXPECT_TRUE(contains(report.warnings(), expected));
    }
  }
}

// Bytes that are no record after the last complete one: dropped as garbage, exactly.
TEST(PowerLossTails, GarbageTailsOnPcapCanLogAndCaptures) {
  for (const std::string& file : {std::string(kLidarPcap), std::string(kCanLog), std::string(kCapturesJsonl)}) {
    SCOPED_TRACE(file);
    const fs::path dir = copy_of_clean("garbage");
    mark_recording(dir);
    append_bytes(dir / file, test::garbage(3000, 5));
    const ReadBack got = read_all(dir);
    for (const std::string& f : kStreams) EXPECT_EQ(got.tails.at(f).records, record_ends(f).size()) << f;
    const io::DroppedTail& tail = got.tails.at(file).tail;
    EXPECT_EQ(tail.bytes, 3000u);
    EXPECT_TRUE(tail.garbage);
    EXPECT_EQ(got.dropped, std::vector<std::string>{file + ": 3,000 bytes after the last complete " +
                                                    record_name(file) + " dropped (garbage)"});
    const RecoveryResult rec = recover_bundle(dir.string());
    EXPECT_EQ(rec.manifest.closing_state, ClosingState::kRecovered);
  }
}

// Cut inside a random record, alone and followed by a 4 KiB zero fill (a power cut between the
// data and the block allocation): the records before the cut are read, the cut one is the tail.
TEST(PowerLossTails, CutAtRandomOffsetsWithAndWithoutZeroFill) {
  std::mt19937_64 rng(2026);
  for (const std::string& file : {std::string(kLidarPcap), std::string(kCanLog), std::string(kImuXbus)}) {
    const std::vector<std::uint64_t> ends = record_ends(file);
    ASSERT_GT(ends.size(), 10u) << file;
    for (int round = 0; round < 4; ++round) {
      const std::size_t k = 1 + static_cast<std::size_t>(rng() % (ends.size() - 1));  // the record cut
      const std::uint64_t begin = ends[k - 1], end = ends[k];
      const std::uint64_t cut = begin + 1 + rng() % (end - begin - 1);
      const bool fill = round % 2 == 1;
      SCOPED_TRACE(file + " cut at " + std::to_string(cut) + " inside record " + std::to_string(k) +
                   (fill ? " + 4096 zeros" : ""));
      const fs::path dir = copy_of_clean("cut");
      mark_recording(dir);
      fs::resize_file(dir / file, cut);
      if (fill) append_bytes(dir / file, std::vector<std::uint8_t>(4096, 0));
      const ReadBack got = read_all(dir);
      const StreamTail& t = got.tails.at(file);
      EXPECT_EQ(t.records, k);
      EXPECT_EQ(t.tail.offset, begin);
      EXPECT_EQ(t.tail.bytes, fs::file_size(dir / file) - begin);
      EXPECT_GE(t.tail.zero_bytes, fill ? 4096u : 0u);
      EXPECT_FALSE(t.tail.garbage);
      ASSERT_EQ(got.dropped.size(), 1u);
      EXPECT_NE(got.dropped[0].find(std::string("an incomplete ") + record_name(file)), std::string::npos)
          << got.dropped[0];
      const RecoveryResult rec = recover_bundle(dir.string());
      EXPECT_EQ(rec.manifest.files.at(file).records, k);
      const CheckReport report = check_bundle(dir.string());
      EXPECT_TRUE(contains(report.warnings(), got.dropped[0]));
      for (const std::string& e : report.errors()) EXPECT_EQ(e.find("dropped"), std::string::npos) << e;
    }
  }
}

// A bundle whose manifest says it was closed cleanly must not end in a tail: check says so.
TEST(PowerLossTails, TailOfACleanlyClosedBundleIsACheckError) {
  const fs::path dir = copy_of_clean("clean_with_tail");
  append_bytes(dir / kCanLog, std::vector<std::uint8_t>(65536, 0));
  const CheckReport report = check_bundle(dir.string());
  EXPECT_FALSE(report.ok());
  EXPECT_TRUE(contains(report.errors(), "can.log: 65,536 bytes after the last complete line dropped (zero-filled) "
                                        "(the manifest says the bundle was closed cleanly)"));
  EXPECT_THROW(recover_bundle(dir.string()), std::runtime_error);  // clean: nothing to recover
}

// The appending writers leave the streams alone: recover rewrites the manifest only.
TEST(PowerLossTails, RecoverTouchesOnlyTheManifest) {
  const fs::path dir = copy_of_clean("recover_only_manifest");
  mark_recording(dir);
  append_bytes(dir / kCanLog, std::vector<std::uint8_t>(1024, 0));
  append_bytes(dir / kLidarPcap, test::garbage(500, 9));
  std::map<std::string, std::vector<std::uint8_t>> before;
  for (const std::string& f : kStreams) before[f] = armap::test::read_file((dir / f).string());
  recover_bundle(dir.string());
  for (const std::string& f : kStreams) EXPECT_EQ(armap::test::read_file((dir / f).string()), before[f]) << f;
}

// Damage in the middle is not a tail: readers still refuse it, naming the place.
TEST(PowerLossTails, DamageInTheMiddleStaysAnError) {
  const fs::path dir = copy_of_clean("middle");
  std::vector<std::uint8_t> can = armap::test::read_file((dir / kCanLog).string());
  const std::vector<std::uint64_t> ends = record_ends(kCanLog);
  std::fill(can.begin() + static_cast<std::ptrdiff_t>(ends[99]), can.begin() + static_cast<std::ptrdiff_t>(ends[99] + 20), 0);
  armap::test::write_file((dir / kCanLog).string(), can);
  try {
    read_all(dir);
    FAIL() << "damage in the middle of can.log was read as if nothing happened";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("can.log:101: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("line 102 is a valid frame again"), std::string::npos) << e.what();
  }
  const CheckReport report = check_bundle(dir.string());
  EXPECT_TRUE(contains(report.errors(), "can.log:101: "));
  bool counted = false;  // the 100 frames before the damage are counted, not 0
  for (const auto& [name, value] : report.figures()) counted |= name == "can frames" && value == "100";
  EXPECT_TRUE(counted);
}

}  // namespace
}  // namespace armap::bundle
